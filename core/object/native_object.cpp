#include "object/native_object.h"

#include "object/heap_account.h"

namespace tg {

NativeObject::~NativeObject() { heap::discharge(charged_); }

void NativeObject::recharge() {
  const size_t now = byteSize();
  if (now > charged_) {
    heap::charge(now - charged_);  // throws before charged_ changes: the account stays exact
  } else {
    heap::discharge(charged_ - now);
  }
  charged_ = now;
}

}  // namespace tg
