// throwError: the one way natives and the VM raise a tgLang error.
#include "object/errors.h"

namespace tg {

void throwError(std::string_view category, std::string message) {
  throw ThrownError(make<ErrorObject>(std::string(category), std::move(message)));
}

}  // namespace tg
