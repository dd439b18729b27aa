// libFuzzer target for the .tgb reader (CBOR decoder, Program decoder, verifier) and the
// disassembler. decodeProgram must either return a verified Program or throw TgbError:
// a crash, any other exception, a sanitizer report, a leak or a hang is a bug. A Program
// it returns must disassemble and re-encode to bytes that decode again.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "bytecode/disasm.h"
#include "bytecode/tgb.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  tg::Program program;
  try {
    program = tg::decodeProgram(data, size);
  } catch (const tg::TgbError&) {
    return 0;
  }
  (void)tg::disassemble(program, true);
  const std::vector<std::uint8_t> again = tg::encodeProgram(program);
  try {
    (void)tg::decodeProgram(again);
  } catch (const tg::TgbError&) {
    std::abort();  // a verified program must survive a round trip
  }
  return 0;
}
