// .tgb files: a TGBC Program serialised as one CBOR (RFC 8949) map.
//
// Format version 1 (text keys; the encoder writes them in this order, the decoder accepts
// any order, rejects duplicate keys and ignores unknown keys):
//   "magic"          "TGBC"                    (always the first entry; see looksLikeTgb)
//   "version"        1
//   "constants"      [[kind, value], ...]      kind 0 = int (CBOR int, full int64),
//                                              1 = double (float64, bit-exact),
//                                              2 = string (text)
//   "strings"        [text, ...]
//   "types"          [text, ...]
//   "natives"        [text, ...]               registry keys
//   "functions"      [{"name", "numParams", "numLocals", "maxStack", "cached",
//                      "returnsValue", "paramTypes": [text...],
//                      "code": bytes   (little-endian int32 words),
//                      "locs": bytes   (little-endian int32 quadruples pc, file, line, col),
//                      "localNames": [text...], "file", "line"}, ...]
//   "specials"       [{"name", "fields": [text...], "fieldTypes": [text...]}, ...]
//   "globals"        [[name, type], ...]
//   "tests"          [[name, function], ...]
//   "files"          [[path, text], ...]       source text is kept for stack traces
//   "scriptFunction" int
//   "mainFunction"   int (-1: no main)
//   "mainTakesArgs"  bool
// Every key is required. decodeProgram runs verifyProgram (compiler/verifier.h) on the
// result, so a Program it returns is safe to link and run.
#pragma once
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "bytecode/bytecode.h"

namespace tg {

class TgbError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

constexpr int kTgbFormatVersion = 2;  // 2: double for-loops keep 5 slots, parfor bodies end inclusively

std::vector<uint8_t> encodeProgram(const Program& program);

// Throws TgbError (or its subclass VerifyError) on malformed or unverifiable input.
Program decodeProgram(const uint8_t* data, size_t n);
inline Program decodeProgram(const std::vector<uint8_t>& data) {
  return decodeProgram(data.data(), data.size());
}

// Cheap sniff: does the buffer start like a .tgb file written by encodeProgram?
bool looksLikeTgb(const uint8_t* data, size_t n);

}  // namespace tg
