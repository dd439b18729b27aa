// Welding corner positions into shared vertices (what an STL reader needs: the format
// stores three positions per triangle). Each distinct position gets one vertex id, in order
// of first occurrence, and is appended to `positions` (x y z per vertex). Equal means equal
// bits, except that -0 and +0 are one value (so NaNs weld only with the same bits).
//
// Open addressing with linear probing; a slot holds the (normalised) coordinate bits and the
// id, so a hit costs one probe of the table and never a look at `positions`. Nothing is
// allocated per corner. T is the coordinate type of the input (float for binary STL: 16-byte
// slots; double otherwise).
#pragma once
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

#include "geom/geom_error.h"

namespace tg::geom {

template <class T>
class CornerWelder {
  static_assert(std::is_same_v<T, float> || std::is_same_v<T, double>);
  using Bits = std::conditional_t<std::is_same_v<T, float>, uint32_t, uint64_t>;

 public:
  // expectedCorners sizes the table (a closed triangle mesh has about corners / 6
  // vertices); it grows past a load of 0.7.
  CornerWelder(std::vector<double>& positions, size_t expectedCorners) : pos_(positions) {
    size_t c = 16;
    while (c < expectedCorners / 3) c <<= 1;
    slots_.assign(c, Slot{});
    mask_ = c - 1;
  }

  int64_t add(T x, T y, T z) {
    ++corners_;
    const Bits kx = bits(x), ky = bits(y), kz = bits(z);
    size_t i = static_cast<size_t>(hash(kx, ky, kz)) & mask_;
    for (;;) {
      const Slot& s = slots_[i];
      if (s.id == 0) break;
      if (s.x == kx && s.y == ky && s.z == kz) return s.id - 1;
      i = (i + 1) & mask_;
    }
    if (count_ >= UINT32_MAX - 1) fail(ErrorKind::Memory, "more than 2^32 distinct vertices to weld");
    slots_[i] = Slot{kx, ky, kz, static_cast<uint32_t>(++count_)};
    pos_.insert(pos_.end(), {static_cast<double>(x), static_cast<double>(y), static_cast<double>(z)});
    if (10 * count_ > 7 * slots_.size()) grow();
    return static_cast<int64_t>(count_ - 1);
  }

  // A hint that add(x, y, z) follows soon: loads its slot into the cache meanwhile (the
  // table is far larger than the cache, so a probe is mostly a wait for memory).
  void prefetch(T x, T y, T z) const {
#if defined(__GNUC__) || defined(__clang__)
    __builtin_prefetch(&slots_[static_cast<size_t>(hash(bits(x), bits(y), bits(z))) & mask_]);
#endif
  }

  int64_t corners() const { return corners_; }    // add() calls
  int64_t vertices() const { return static_cast<int64_t>(count_); }  // distinct positions

 private:
  struct Slot {
    Bits x = 0, y = 0, z = 0;
    uint32_t id = 0;  // vertex id + 1; 0 = empty
  };

  static Bits bits(T v) {
    if (v == 0) v = 0;  // -0 -> +0
    Bits b;
    std::memcpy(&b, &v, sizeof b);
    return b;
  }
  static uint64_t hash(Bits x, Bits y, Bits z) {
    uint64_t h = static_cast<uint64_t>(x) * 0x9E3779B97F4A7C15ull;
    h = (h ^ (h >> 29) ^ static_cast<uint64_t>(y)) * 0xBF58476D1CE4E5B9ull;
    h = (h ^ (h >> 32) ^ static_cast<uint64_t>(z)) * 0x94D049BB133111EBull;
    return h ^ (h >> 31);
  }
  void grow() {
    std::vector<Slot> old(slots_.size() * 2, Slot{});
    old.swap(slots_);
    mask_ = slots_.size() - 1;
    for (const Slot& s : old) {
      if (s.id == 0) continue;
      size_t i = static_cast<size_t>(hash(s.x, s.y, s.z)) & mask_;
      while (slots_[i].id != 0) i = (i + 1) & mask_;
      slots_[i] = s;
    }
  }

  std::vector<double>& pos_;
  std::vector<Slot> slots_;
  size_t mask_ = 0;
  size_t count_ = 0;
  int64_t corners_ = 0;
};

}  // namespace tg::geom
