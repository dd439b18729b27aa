// libFuzzer target for the .tgvis reader (core/vis/tgvis_reader.cpp). decodeTgvis must
// either return a Scene or throw TgvisError of kind Malformed, whatever the bytes. A Scene
// it returns that the writer also accepts (the reader is more lenient: f32 floats, NaN
// positions, colours out of [0, 1], unknown colormaps) must encode to bytes that decode to
// a scene encoding to the same bytes. A crash, any other exception, a sanitizer report or
// a hang is a bug. Seeds: the tgvis_fixtures files (scripts/test.sh).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "vis/tgvis_reader.h"
#include "vis/tgvis_writer.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tg::vis;
  Scene scene;
  try {
    scene = decodeTgvis(std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const TgvisError& e) {
    if (e.kind != TgvisErrorKind::Malformed) std::abort();
    return 0;
  }
  std::string bytes;
  try {
    bytes = encodeTgvis(scene);
  } catch (const TgvisError& e) {
    if (e.kind != TgvisErrorKind::InvalidScene) std::abort();
    return 0;
  }
  // What the writer wrote, the reader reads, and it writes the same bytes again.
  if (encodeTgvis(decodeTgvis(bytes)) != bytes) std::abort();
  return 0;
}
