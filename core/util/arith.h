// tgLang's arithmetic rules, in one place for everything that computes them: the
// optimiser's constant folding, both instruction loops, the array kernels and the array
// methods. A rule changed here changes everywhere, so `2 + 3` folded, run and broadcast
// over an array can never disagree.
//
// int:    + - * and unary - wrap around (two's complement), as does abs(INT64_MIN);
//         a / b truncates and a % b takes the dividend's sign (b != 0; INT64_MIN / -1
//         wraps, x % -1 is 0); a ** e for e >= 0 by squaring, wrapping.
// double: IEEE-754; % is fmod, ** is pow.
#pragma once
#include <cmath>
#include <cstdint>

namespace tg::arith {

inline int64_t add(int64_t a, int64_t b) { return static_cast<int64_t>(static_cast<uint64_t>(a) + static_cast<uint64_t>(b)); }
inline int64_t sub(int64_t a, int64_t b) { return static_cast<int64_t>(static_cast<uint64_t>(a) - static_cast<uint64_t>(b)); }
inline int64_t mul(int64_t a, int64_t b) { return static_cast<int64_t>(static_cast<uint64_t>(a) * static_cast<uint64_t>(b)); }
inline int64_t neg(int64_t a) { return sub(0, a); }
inline int64_t abs(int64_t a) { return a < 0 ? neg(a) : a; }

// For b != 0 (callers raise tgValueError "division by zero" first).
inline int64_t divNonZero(int64_t a, int64_t b) { return b == -1 ? neg(a) : a / b; }
inline int64_t modNonZero(int64_t a, int64_t b) { return b == -1 ? 0 : a % b; }

// For e >= 0 (callers raise tgValueError for a negative exponent first).
inline int64_t powNonNegative(int64_t base, int64_t e) {
  uint64_t r = 1, b = static_cast<uint64_t>(base);
  while (e > 0) {
    if (e & 1) r *= b;
    b *= b;
    e >>= 1;
  }
  return static_cast<int64_t>(r);
}

inline double mod(double a, double b) { return std::fmod(a, b); }
inline double pow(double a, double b) { return b == 2.0 ? a * a : std::pow(a, b); }

}  // namespace tg::arith
