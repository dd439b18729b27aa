// tg::trig::sin/cos: accuracy against long-double libm, identity of the scalar and array
// forms, and the special values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "util/trig.h"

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

using tg::trig::BlockPlan;
constexpr BlockPlan kPlans[] = {BlockPlan::TwoPass, BlockPlan::GuessFirst};
const char* planName(BlockPlan p) { return p == BlockPlan::TwoPass ? "TwoPass" : "GuessFirst"; }

// out[k] against the scalar form of in[k], bit for bit, under one plan.
void expectScalarBits(const double* in, size_t n, BlockPlan plan, const char* where) {
  std::vector<double> s(n), c(n);
  tg::trig::sin(in, s.data(), n, plan);
  tg::trig::cos(in, c.data(), n, plan);
  for (size_t k = 0; k < n; ++k) {
    const double ss = tg::trig::sin(in[k]), cc = tg::trig::cos(in[k]);
    ASSERT_EQ(std::memcmp(&s[k], &ss, sizeof ss), 0) << "sin(" << in[k] << "), " << where << ", " << planName(plan);
    ASSERT_EQ(std::memcmp(&c[k], &cc, sizeof cc), 0) << "cos(" << in[k] << "), " << where << ", " << planName(plan);
  }
  std::vector<double> inPlace(in, in + n);  // out == x is allowed
  tg::trig::sin(inPlace.data(), inPlace.data(), n, plan);
  EXPECT_EQ(std::memcmp(inPlace.data(), s.data(), n * sizeof(double)), 0) << where << ", in place, " << planName(plan);
}

TEST(Trig, ArrayFormsEqualTheScalarFormsBitForBit) {
  std::vector<double> xs = inputs();
  xs.push_back(1e7);  // beyond the fast range: the libm fallback, in both forms
  xs.push_back(-3e300);
  xs.push_back(std::numeric_limits<double>::infinity());
  for (BlockPlan plan : kPlans) expectScalarBits(xs.data(), xs.size(), plan, "inputs()");
  std::vector<double> s(xs.size());  // the plain overload is one of the plans
  tg::trig::sin(xs.data(), s.data(), xs.size());
  std::vector<double> p(xs.size());
  tg::trig::sin(xs.data(), p.data(), xs.size(), tg::trig::kTargetPlan);
  EXPECT_EQ(std::memcmp(s.data(), p.data(), s.size() * sizeof(double)), 0);
}

// GuessFirst must notice each way a block can break its guess: one lane of the other
// parity, one lane to refine (the double nearest a multiple of pi/2), one lane for libm
// (large, inf or nan), in the first lane or the last; and carry on guessing after.
TEST(Trig, GuessFirstFallsBackOnEveryBrokenGuess) {
  const double nearPi = 3.141592653589793, nearHalfPi = 1.5707963267948966;
  const double breakers[] = {nearPi - 1.0,  // quadrant 1 among quadrant 2 (parity)
                             nearPi,        // quadrant 2, remainder cancels (refine)
                             1.7e6, -1.7e6, 8.5e5, 1e10, -3e12, std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::quiet_NaN()};
  for (double base : {nearPi + 0.01, nearHalfPi + 0.01, 0.01}) {
    for (double breaker : breakers) {
      for (size_t at : {size_t{0}, size_t{1}, size_t{255}, size_t{300}}) {
        std::vector<double> xs;
        for (int k = 0; k < 768; ++k) xs.push_back(base + k * 1e-6);
        xs[at] = breaker;
        for (BlockPlan plan : kPlans) expectScalarBits(xs.data(), xs.size(), plan, "broken guess");
      }
    }
  }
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
      const std::string where = "n " + std::to_string(n) + ", offset " + std::to_string(offset);
      for (BlockPlan plan : kPlans) expectScalarBits(xs.data() + offset, n, plan, where.c_str());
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

namespace {

double ulpDiff(double a, double b) {
  if (a == b) return 0;
  return std::fabs(a - b) / std::fabs(std::nextafter(b, INFINITY) - b);
}

TEST(TrigAtan2, WithinAFewUlpOfLibmAndItsSpecialCases) {
  uint64_t s = 12345;
  auto next = [&] {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s >> 11) * 0x1.0p-53;
  };
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    const double y = (next() - 0.5) * std::pow(10.0, 8 * (next() - 0.5));
    const double x = (next() - 0.5) * std::pow(10.0, 8 * (next() - 0.5));
    worst = std::max(worst, ulpDiff(tg::trig::atan2(y, x), std::atan2(y, x)));
  }
  EXPECT_LE(worst, 4.0);
  const double inf = INFINITY;
  for (double y : {0.0, -0.0, 1.0, -1.0, inf, -inf})
    for (double x : {0.0, -0.0, 1.0, -1.0, inf, -inf}) {
      const double a = tg::trig::atan2(y, x), b = std::atan2(y, x);
      EXPECT_LE(ulpDiff(a, b), 1.0) << y << " " << x;
      EXPECT_EQ(std::signbit(a), std::signbit(b)) << y << " " << x;
    }
  EXPECT_TRUE(std::isnan(tg::trig::atan2(NAN, 1.0)));
}

TEST(TrigLog, WithinAFewUlpOfLibmAndItsSpecialCases) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> expo(-1000.0, 1000.0);
  double worst = 0;
  for (int k = 0; k < 200000; ++k) {
    const double x = std::exp2(expo(rng)) * (1.0 + 1e-3 * (rng() % 1000));
    worst = std::max(worst, ulpDiff(tg::trig::log(x), std::log(x)));
  }
  for (double x : {1.0, 2.0, 0.5, 1e-310, 0.7071067811865476, 1.4142135623730951, 1.0000000000000002, 0.9999999999999999})
    worst = std::max(worst, ulpDiff(tg::trig::log(x), std::log(x)));
  EXPECT_LE(worst, 2.0);
  EXPECT_EQ(tg::trig::log(1.0), 0.0);
  EXPECT_EQ(tg::trig::log(0.0), -INFINITY);
  EXPECT_EQ(tg::trig::log(INFINITY), INFINITY);
  EXPECT_TRUE(std::isnan(tg::trig::log(-1.0)));
  EXPECT_TRUE(std::isnan(tg::trig::log(NAN)));
}

TEST(TrigAtan2, ArrayFormGivesTheScalarBits) {
  // Random pairs over many magnitudes, both signs, and every special value mixed in at
  // every lane position; odd lengths leave a scalar tail.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), expo(-40.0, 40.0);
  const double specials[] = {0.0, -0.0, INFINITY, -INFINITY, NAN, 1e-310, -1e-310, 1.0, -1.0, 0.41421356237309503};
  std::vector<double> ys, xs;
  for (int k = 0; k < 100003; ++k) {
    ys.push_back(unit(rng) * std::exp2(expo(rng)));
    xs.push_back(unit(rng) * std::exp2(expo(rng)));
    if (k % 7 == 0) ys.back() = specials[rng() % 10];
    if (k % 5 == 0) xs.back() = specials[rng() % 10];
  }
  std::vector<double> out(ys.size());
  tg::trig::atan2(ys.data(), xs.data(), out.data(), ys.size());
  for (size_t k = 0; k < ys.size(); ++k) {
    const double want = tg::trig::atan2(ys[k], xs[k]);
    uint64_t a, b;
    std::memcpy(&a, &out[k], 8);
    std::memcpy(&b, &want, 8);
    if (std::isnan(want)) EXPECT_TRUE(std::isnan(out[k])) << k;
    else ASSERT_EQ(a, b) << "y " << ys[k] << " x " << xs[k];
  }
}

}  // namespace
