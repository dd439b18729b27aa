// tg::trig::sin/cos: accuracy against long-double libm, identity of the scalar and array
// forms, and the special values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "runtime/trig.h"

namespace {

int64_t orderedBits(double d) {  // doubles in order as integers, so ulp distance is a difference
  int64_t i;
  std::memcpy(&i, &d, sizeof i);
  return i < 0 ? std::numeric_limits<int64_t>::min() - i : i;
}
int64_t ulpsApart(double a, double b) { return std::llabs(orderedBits(a) - orderedBits(b)); }

// Inputs: a uniform sweep, random magnitudes up to the fallback bound, and the doubles
// next to multiples of pi/2 (where reduction loses the most bits).
std::vector<double> inputs() {
  std::vector<double> xs;
  for (int k = -20000; k <= 20000; ++k) xs.push_back(k * 1e-3);
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> expo(-30.0, std::log2(1.6e6));
  for (int k = 0; k < 200000; ++k) {
    const double x = std::exp2(expo(rng));
    xs.push_back((rng() & 1) ? x : -x);
  }
  const long double halfPi = 1.5707963267948966192313216916397514L;
  for (int64_t n = 1; n < 1000000; n = n * 3 / 2 + 1) {
    const double x = static_cast<double>(n * halfPi);
    double lo = x, hi = x;
    for (int s = 0; s < 4; ++s) {
      xs.push_back(lo);
      xs.push_back(hi);
      lo = std::nextafter(lo, 0.0);
      hi = std::nextafter(hi, 1e300);
    }
  }
  return xs;
}

TEST(Trig, WithinOneUlpOfLongDoubleLibm) {
  int64_t worstSin = 0, worstCos = 0;
  for (double x : inputs()) {
    const int64_t ds = ulpsApart(tg::trig::sin(x), static_cast<double>(std::sin(static_cast<long double>(x))));
    const int64_t dc = ulpsApart(tg::trig::cos(x), static_cast<double>(std::cos(static_cast<long double>(x))));
    worstSin = std::max(worstSin, ds);
    worstCos = std::max(worstCos, dc);
    ASSERT_LE(ds, 1) << "sin(" << x << ")";
    ASSERT_LE(dc, 1) << "cos(" << x << ")";
  }
  EXPECT_LE(worstSin, 1);
  EXPECT_LE(worstCos, 1);
}

TEST(Trig, ArrayFormsEqualTheScalarFormsBitForBit) {
  std::vector<double> xs = inputs();
  xs.push_back(1e7);  // beyond the fast range: the libm fallback, in both forms
  xs.push_back(-3e300);
  xs.push_back(std::numeric_limits<double>::infinity());
  std::vector<double> s(xs.size()), c(xs.size());
  tg::trig::sin(xs.data(), s.data(), xs.size());
  tg::trig::cos(xs.data(), c.data(), xs.size());
  for (size_t k = 0; k < xs.size(); ++k) {
    const double ss = tg::trig::sin(xs[k]), cc = tg::trig::cos(xs[k]);
    ASSERT_EQ(std::memcmp(&s[k], &ss, sizeof ss), 0) << "sin(" << xs[k] << ")";
    ASSERT_EQ(std::memcmp(&c[k], &cc, sizeof cc), 0) << "cos(" << xs[k] << ")";
  }
  std::vector<double> inPlace = xs;  // out == x is allowed
  tg::trig::sin(inPlace.data(), inPlace.data(), inPlace.size());
  EXPECT_EQ(std::memcmp(inPlace.data(), s.data(), s.size() * sizeof(double)), 0);
}

// The array forms work in blocks of 256 and vectors of 2 or 4 lanes: every length and
// alignment must give the scalar bits, with the quadrant parity uniform in a block (one
// kernel runs), mixed (both run) and with lanes that take libm's fallback.
TEST(Trig, ArrayFormsMatchForEveryLengthAndAlignment) {
  std::vector<double> xs;
  for (int k = 0; k < 1200; ++k) xs.push_back(0.3 + k * 1e-4);            // quadrant 0 only
  for (int k = 0; k < 600; ++k) xs.push_back(1.6 + k * 1e-4);             // quadrant 1 only
  for (int k = 0; k < 600; ++k) xs.push_back(k * 0.37 - 100.0);           // mixed
  for (int k = 0; k < 300; ++k) xs.push_back(k % 7 == 0 ? 2e6 + k : k * 0.5);  // some libm lanes
  for (size_t offset : {0, 1, 3}) {
    for (size_t n : {0, 1, 2, 3, 5, 8, 255, 256, 257, 511, 1023, 2699}) {
      const double* in = xs.data() + offset;
      std::vector<double> s(n), c(n);
      tg::trig::sin(in, s.data(), n);
      tg::trig::cos(in, c.data(), n);
      for (size_t k = 0; k < n; ++k) {
        const double ss = tg::trig::sin(in[k]), cc = tg::trig::cos(in[k]);
        ASSERT_EQ(std::memcmp(&s[k], &ss, sizeof ss), 0) << "sin(" << in[k] << "), n " << n << ", offset " << offset;
        ASSERT_EQ(std::memcmp(&c[k], &cc, sizeof cc), 0) << "cos(" << in[k] << "), n " << n << ", offset " << offset;
      }
    }
  }
}

TEST(Trig, SpecialValues) {
  EXPECT_EQ(tg::trig::sin(0.0), 0.0);
  EXPECT_TRUE(std::signbit(tg::trig::sin(-0.0)));
  EXPECT_EQ(tg::trig::cos(0.0), 1.0);
  EXPECT_EQ(tg::trig::cos(-0.0), 1.0);
  EXPECT_EQ(tg::trig::sin(1e-300), 1e-300);
  EXPECT_EQ(tg::trig::sin(5e-324), 5e-324);  // subnormal
  EXPECT_TRUE(std::isnan(tg::trig::sin(std::numeric_limits<double>::infinity())));
  EXPECT_TRUE(std::isnan(tg::trig::cos(-std::numeric_limits<double>::infinity())));
  EXPECT_TRUE(std::isnan(tg::trig::sin(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_EQ(tg::trig::sin(1e22), std::sin(1e22));  // fallback range
  EXPECT_EQ(tg::trig::sin(1.0), 0.8414709848078965);
  EXPECT_EQ(tg::trig::cos(1.0), 0.5403023058681398);
}

}  // namespace
