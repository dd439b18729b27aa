// Reading a .tgvis file back into a Scene (docs/tgvis.md). The bytes are untrusted: every
// header field, the JSON, every buffer (dtype, shape, offset, length, alignment), every
// reference and every stored index is checked, and anything wrong throws TgvisError of
// kind Malformed (IO for a file that cannot be read) whose message says what and where.
// Used by the tests; the Studio reads files with web/tgvis.js.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "vis/scene.h"
#include "vis/tgvis_error.h"

namespace tg::vis {

struct TgvisInfo {
  uint16_t major = 0, minor = 0;
  std::string generator;
  // Structures and quantities skipped because their kind (or location) is not one this
  // reader knows: docs/tgvis.md, section 6.
  std::vector<std::string> warnings;
};

// f32 buffers come back as doubles (the float's exact value).
Scene decodeTgvis(std::string_view bytes, TgvisInfo* info = nullptr);
Scene readTgvis(const std::string& path, TgvisInfo* info = nullptr);

}  // namespace tg::vis
