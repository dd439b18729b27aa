// Constants of the .tgvis container (docs/tgvis.md, section 1) shared by the writer and
// the reader.
#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace tg::vis {

inline constexpr char kTgvisMagic[4] = {'T', 'G', 'V', 'S'};
inline constexpr uint16_t kTgvisMajor = 1;
inline constexpr uint16_t kTgvisMinor = 0;
inline constexpr size_t kTgvisHeaderSize = 24;
inline constexpr size_t kTgvisAlignment = 16;       // of every buffer, in the file
inline constexpr uint64_t kTgvisMaxSafeInteger = (uint64_t(1) << 53) - 1;  // JavaScript's
inline constexpr int kTgvisMaxJsonDepth = 64;

enum class DType { F64, F32, I32, U32, I16, U16, I8, U8 };

inline const char* toString(DType d) {
  switch (d) {
    case DType::F64: return "f64";
    case DType::F32: return "f32";
    case DType::I32: return "i32";
    case DType::U32: return "u32";
    case DType::I16: return "i16";
    case DType::U16: return "u16";
    case DType::I8: return "i8";
    case DType::U8: return "u8";
  }
  return "?";
}

inline size_t dtypeSize(DType d) {
  switch (d) {
    case DType::F64: return 8;
    case DType::F32: case DType::I32: case DType::U32: return 4;
    case DType::I16: case DType::U16: return 2;
    case DType::I8: case DType::U8: return 1;
  }
  return 1;
}

inline std::optional<DType> dtypeFromString(const std::string& s) {
  for (auto d : {DType::F64, DType::F32, DType::I32, DType::U32, DType::I16, DType::U16, DType::I8, DType::U8})
    if (s == toString(d)) return d;
  return std::nullopt;
}

}  // namespace tg::vis
