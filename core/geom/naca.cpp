#include "geom/naca.h"

#include <cctype>
#include <cmath>
#include <functional>
#include <map>
#include <mutex>
#include <tuple>

#include "geom/geom_error.h"
#include "util/trig.h"

namespace tg::geom {

namespace {

constexpr double kPi = 3.14159265358979323846;

[[noreturn]] void badCode(const char* series, const std::string& code, const std::string& why) {
  fail(ErrorKind::Value, std::string("unknown ") + series + " code \"" + code + "\": " + why);
}

bool allDigits(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

int digit(const std::string& s, size_t i) { return s[i] - '0'; }

// ---------------------------------------------------------------- thickness forms

// NACA 4-digit half thickness for thickness ratio t (Jacobs, Ward & Pinkerton 1933, NACA
// Report 460); a4 = 0.1036 closes the trailing edge, 0.1015 is the original (open) form.
double thickness4(double x, double t, bool closed) {
  const double a4 = closed ? 0.1036 : 0.1015;
  return 5.0 * t * (0.2969 * std::sqrt(x) - 0.1260 * x - 0.3516 * x * x + 0.2843 * x * x * x - a4 * x * x * x * x);
}

// NACA 4-digit-modified half thickness (Stack & von Doenhoff 1934, NACA Report 492; the
// form of Abbott & von Doenhoff, "Theory of Wing Sections", sec. 6.4): for x < m
// y = t/0.2 (a0 sqrt(x) + a1 x + a2 x^2 + a3 x^3), aft y = t/0.2 (d0 + d1 (1-x) +
// d2 (1-x)^2 + d3 (1-x)^3), with maximum thickness at m, leading-edge radius index I
// (a0 = 0.296904 I / 6) and trailing-edge slope d1 from the book's table (interpolated).
struct Modified4 {
  double a[4], d[4], m;
};
Modified4 modified4(double m, double leIndex, bool closed) {
  Modified4 f{};
  f.m = m;
  // d1 against m (Abbott & von Doenhoff table): 0.2 -> 0.200, 0.3 -> 0.234, 0.4 -> 0.315,
  // 0.5 -> 0.465, 0.6 -> 0.700; linear in between
  const double ms[5] = {0.2, 0.3, 0.4, 0.5, 0.6}, d1s[5] = {0.200, 0.234, 0.315, 0.465, 0.700};
  int k = 0;
  while (k < 3 && m > ms[k + 1]) ++k;
  const double w = std::clamp((m - ms[k]) / (ms[k + 1] - ms[k]), 0.0, 1.0);
  f.d[0] = closed ? 0.0 : 0.002;
  f.d[1] = d1s[k] + w * (d1s[k + 1] - d1s[k]);
  const double s = 1.0 - m;
  // aft: y(m) = 0.1, y'(m) = 0
  //   d2 s^2 + d3 s^3 = 0.1 - d0 - d1 s;   2 d2 s + 3 d3 s^2 = -d1
  const double r1 = 0.1 - f.d[0] - f.d[1] * s, r2 = -f.d[1];
  f.d[3] = (r2 * s - 2.0 * r1) / (s * s * s);
  f.d[2] = (r1 - f.d[3] * s * s * s) / (s * s);
  // fore: a0 from the radius; y(m) = 0.1, y'(m) = 0, y''(m) equal to the aft side's
  f.a[0] = 0.296904 * leIndex / 6.0;
  const double ypp = 2.0 * f.d[2] + 6.0 * f.d[3] * s;  // aft second derivative at m (d/dx twice)
  const double sm = std::sqrt(m);
  // unknowns a1, a2, a3:
  //   a1 m + a2 m^2 + a3 m^3 = 0.1 - a0 sqrt(m)
  //   a1 + 2 a2 m + 3 a3 m^2 = -a0 / (2 sqrt(m))
  //   2 a2 + 6 a3 m = ypp + a0 / (4 m^1.5)
  const double b1 = 0.1 - f.a[0] * sm, b2 = -f.a[0] / (2.0 * sm), b3 = ypp + f.a[0] / (4.0 * m * sm);
  // eliminate: from the last two, a2 = (b3 - 6 a3 m) / 2; a1 = b2 - 2 a2 m - 3 a3 m^2
  //   = b2 - b3 m + 6 a3 m^2 - 3 a3 m^2 = b2 - b3 m + 3 a3 m^2
  // first: (b2 - b3 m + 3 a3 m^2) m + (b3 - 6 a3 m) m^2 / 2 + a3 m^3 = b1
  //   b2 m - b3 m^2 / 2 + a3 m^3 (3 - 3 + 1) = b1
  f.a[3] = (b1 - b2 * m + 0.5 * b3 * m * m) / (m * m * m);
  f.a[2] = 0.5 * (b3 - 6.0 * f.a[3] * m);
  f.a[1] = b2 - b3 * m + 3.0 * f.a[3] * m * m;
  return f;
}
double thicknessModified4(const Modified4& f, double x, double t) {
  double y;
  if (x < f.m) y = f.a[0] * std::sqrt(x) + x * (f.a[1] + x * (f.a[2] + x * f.a[3]));
  else {
    const double s = 1.0 - x;
    y = f.d[0] + s * (f.d[1] + s * (f.d[2] + s * f.d[3]));
  }
  return y * t / 0.2;
}

// ---------------------------------------------------------------- mean lines

MeanLinePoint camber4(double m, double p, double x) {
  if (m == 0) return {};
  if (x < p) return {m / (p * p) * (2 * p * x - x * x), 2 * m / (p * p) * (p - x)};
  const double q = (1 - p) * (1 - p);
  return {m / q * ((1 - 2 * p) + 2 * p * x - x * x), 2 * m / q * (p - x)};
}

// The 5-digit mean lines (Jacobs & Pinkerton 1935, NACA Report 537; reflexed: Report 610),
// k1 = 1: y = (x^3 - 3 r x^2 + r^2 (3 - r) x) / 6 fore of r, r^3 (1 - x) / 6 aft; reflexed
// y = ((x - r)^3 - k21 (1 - r)^3 x - r^3 x + r^3) / 6 fore, (k21 (x - r)^3 - k21 (1 - r)^3
// x - r^3 x + r^3) / 6 aft, k21 = (3 (r - p)^2 - r^3) / (1 - r)^3.
MeanLinePoint camber5Unit(double r, double p, bool reflexed, double x) {
  if (!reflexed) {
    if (x < r) return {(x * x * x - 3 * r * x * x + r * r * (3 - r) * x) / 6, (3 * x * x - 6 * r * x + r * r * (3 - r)) / 6};
    return {r * r * r * (1 - x) / 6, -r * r * r / 6};
  }
  const double k21 = (3 * (r - p) * (r - p) - r * r * r) / ((1 - r) * (1 - r) * (1 - r));
  const double c = k21 * (1 - r) * (1 - r) * (1 - r) + r * r * r;
  if (x < r) return {((x - r) * (x - r) * (x - r) - c * x + r * r * r) / 6, (3 * (x - r) * (x - r) - c) / 6};
  return {(k21 * (x - r) * (x - r) * (x - r) - c * x + r * r * r) / 6, (3 * k21 * (x - r) * (x - r) - c) / 6};
}

// The thin-airfoil integral 2 / pi int_0^pi (dy/dx) cos(n theta) d theta, x = (1 - cos) / 2
// (Simpson's rule on 4000 panels: the slopes are smooth but for a kink at r).
double fourier(const std::function<double(double)>& slope, int n) {
  const int panels = 4000;
  double s = 0;
  for (int k = 0; k <= panels; ++k) {
    const double th = kPi * k / panels;
    const double w = (k == 0 || k == panels) ? 1 : (k % 2 ? 4 : 2);
    s += w * slope(0.5 * (1 - trig::cos(th))) * trig::cos(n * th);
  }
  return 2.0 / kPi * s * (kPi / panels) / 3.0;
}

struct Five {
  double r, k1, p;
  bool reflexed;
};

// r and k1 of a 5-digit mean line for design lift cl and maximum-camber station p: r from
// p = r (1 - sqrt(r / 3)) (where dy/dx = 0), or for the reflexed lines from zero pitching
// moment (A1 = A2 in thin-airfoil theory); then k1 = cl / (pi A1 of the k1 = 1 line), as
// the design lift coefficient is cl_i = pi A1 at the ideal angle.
Five solveFiveDigit(double cl, double p, bool reflexed) {
  Five f{0, 0, p, reflexed};
  auto bisect = [](const std::function<double(double)>& g, double lo, double hi) {
    double glo = g(lo);
    for (int it = 0; it < 60; ++it) {  // (below an ulp of r by then)
      const double mid = 0.5 * (lo + hi), gm = g(mid);
      if ((gm < 0) == (glo < 0)) {
        lo = mid;
        glo = gm;
      } else {
        hi = mid;
      }
    }
    return 0.5 * (lo + hi);
  };
  if (!reflexed) {
    f.r = bisect([&](double r) { return r * (1 - std::sqrt(r / 3)) - p; }, p, 1.0);
  } else {
    f.r = bisect([&](double r) {
      auto s = [&](double x) { return camber5Unit(r, p, true, x).slope; };
      return fourier(s, 1) - fourier(s, 2);
    }, p + 1e-6, 0.9);
  }
  const double a1 = fourier([&](double x) { return camber5Unit(f.r, p, reflexed, x).slope; }, 1);
  f.k1 = cl / (kPi * a1);
  return f;
}

// (the reflexed lines' r takes ~0.5M slope evaluations: solved once per code)
Five fiveDigit(double cl, double p, bool reflexed) {
  static std::mutex mutex;
  static std::map<std::tuple<double, double, bool>, Five> solved;
  std::lock_guard<std::mutex> lock(mutex);
  const auto key = std::make_tuple(cl, p, reflexed);
  auto it = solved.find(key);
  if (it == solved.end()) it = solved.emplace(key, solveFiveDigit(cl, p, reflexed)).first;
  return it->second;
}

// The NACA a-series mean line of uniform load to x = a (Abbott & von Doenhoff eq. 4.26,
// 4.27; NACA Report 824) for design lift cl:
//   y = cl / (2 pi (a + 1)) [ ((a-x)^2 ln|a-x| / 2 - (1-x)^2 ln(1-x) / 2 + (1-x)^2 / 4
//       - (a-x)^2 / 4) / (1 - a) - x ln x + g - h x ],
//   g = -(a^2 (ln(a) / 2 - 1/4) + 1/4) / (1 - a),
//   h = ((1-a)^2 ln(1-a) / 2 - (1-a)^2 / 4) / (1 - a) + g;
// a = 1: y = -cl / (4 pi) ((1-x) ln(1-x) + x ln x).
double xlogx(double x) { return x > 0 ? x * trig::log(x) : 0.0; }
double x2logx(double x) { return x != 0 ? x * x * trig::log(std::fabs(x)) : 0.0; }
MeanLinePoint camberA(double a, double cl, double x) {
  if (cl == 0) return {};
  x = std::clamp(x, 0.0, 1.0);
  if (a >= 1.0) {
    const double k = -cl / (4 * kPi);
    const double ln1 = x < 1 ? trig::log(1.0 - x) : 0.0, lnx = x > 0 ? trig::log(x) : 0.0;
    return {k * (xlogx(1 - x) + xlogx(x)), k * (lnx - ln1)};
  }
  const double g = -(a * a * (0.5 * trig::log(a) - 0.25) + 0.25) / (1 - a);
  const double h = (0.5 * x2logx(1 - a) - 0.25 * (1 - a) * (1 - a)) / (1 - a) + g;
  const double k = cl / (2 * kPi * (a + 1));
  const double y = k * ((0.5 * x2logx(a - x) - 0.5 * x2logx(1 - x) + 0.25 * (1 - x) * (1 - x) - 0.25 * (a - x) * (a - x)) / (1 - a) -
                        xlogx(x) + g - h * x);
  const double lnam = a != x ? trig::log(std::fabs(a - x)) : 0.0, ln1 = x < 1 ? trig::log(1.0 - x) : 0.0, lnx = x > 0 ? trig::log(x) : 0.0;
  const double slope = k * (((1 - x) * ln1 - (a - x) * lnam) / (1 - a) - lnx - 1 - h);
  return {y, slope};
}

// The 6A-series "a = 0.8 (modified)" line (NACA Report 903): the a = 0.8 line with its slope
// held constant from x = 0.85 to the trailing edge, then sheared so the chord line joins
// the leading and trailing edges (y(0) = y(1) = 0).
MeanLinePoint camberA08Modified(double cl, double x) {
  if (cl == 0) return {};
  const MeanLinePoint at = camberA(0.8, cl, 0.85);
  const double yEnd = at.y + at.slope * 0.15;  // the straight part's height at x = 1
  MeanLinePoint p = x <= 0.85 ? camberA(0.8, cl, x) : MeanLinePoint{at.y + at.slope * (x - 0.85), at.slope};
  p.y -= yEnd * x;
  p.slope -= yEnd;
  return p;
}

// ---------------------------------------------------------------- codes

struct Parsed {
  std::string name;
  std::function<MeanLinePoint(double)> camber;
  std::function<double(double, bool)> thickness;  // (x, closed)
};

Parsed parse4(const std::string& code) {
  if (code.size() != 4 || !allDigits(code)) badCode("naca4", code, "expected four digits MPTT, e.g. \"2412\"");
  const double m = digit(code, 0) / 100.0, p = digit(code, 1) / 10.0, t = (digit(code, 2) * 10 + digit(code, 3)) / 100.0;
  if (t <= 0) badCode("naca4", code, "the thickness TT must be positive");
  if ((m > 0) != (p > 0)) badCode("naca4", code, "camber M and its station P must both be zero or both positive");
  return {"NACA " + code, [m, p](double x) { return camber4(m, p, x); },
          [t](double x, bool closed) { return thickness4(x, t, closed); }};
}

Parsed parse5(const std::string& code) {
  if (code.size() != 5 || !allDigits(code)) badCode("naca5", code, "expected five digits LPQTT, e.g. \"23012\"");
  const double cl = 0.15 * digit(code, 0), p = digit(code, 1) / 20.0;
  const int q = digit(code, 2);
  const double t = (digit(code, 3) * 10 + digit(code, 4)) / 100.0;
  if (q > 1) badCode("naca5", code, "the third digit Q is 0 (normal) or 1 (reflexed)");
  if (t <= 0) badCode("naca5", code, "the thickness TT must be positive");
  if (cl > 0 && (p <= 0 || p >= 0.5)) badCode("naca5", code, "the maximum-camber station P must be 1 to 9");
  if (cl == 0) return {"NACA " + code, [](double) { return MeanLinePoint{}; }, [t](double x, bool c) { return thickness4(x, t, c); }};
  const Five f = fiveDigit(cl, p, q == 1);
  return {"NACA " + code,
          [f](double x) {
            MeanLinePoint u = camber5Unit(f.r, f.p, f.reflexed, x);
            return MeanLinePoint{f.k1 * u.y, f.k1 * u.slope};
          },
          [t](double x, bool c) { return thickness4(x, t, c); }};
}

// 6-series: the a-series mean line (a = 1 for the 6-series, a = 0.8 modified for 6A) with
// an approximate thickness form: NACA 4-digit-modified with the family's maximum-thickness
// station and leading-edge radius (docs/naca.md: not the tabulated 6-series ordinates).
Parsed parse6(const std::string& code) {
  const char* why = "expected 6S-LTT, 6S(R)-LTT or 6SALTT, e.g. \"63-212\", \"65(2)-415\", \"63A012\"";
  if (code.size() < 5 || code[0] != '6' || !std::isdigit(static_cast<unsigned char>(code[1]))) badCode("naca6", code, why);
  const int S = digit(code, 1);
  size_t i = 2;
  bool aSeries = false;
  if (i < code.size() && (code[i] == 'A' || code[i] == 'a')) {
    aSeries = true;
    ++i;
  } else {
    if (i < code.size() && code[i] == '(') {  // the low-drag range, e.g. (2)
      const size_t close = code.find(')', i);
      if (close == std::string::npos || !allDigits(code.substr(i + 1, close - i - 1))) badCode("naca6", code, why);
      i = close + 1;
    } else if (i < code.size() && code[i] == ',') {
      i += 2;
    }
    if (i >= code.size() || code[i] != '-') badCode("naca6", code, why);
    ++i;
  }
  const std::string rest = code.substr(std::min(i, code.size()));
  if (rest.size() != 3 || !allDigits(rest)) badCode("naca6", code, why);
  if (S < 3 || S > 7 || (aSeries && S > 5)) badCode("naca6", code, aSeries ? "the 6A-series are 63A, 64A and 65A" : "the 6-series are 63 to 67");
  const double cl = digit(rest, 0) / 10.0, t = (digit(rest, 1) * 10 + digit(rest, 2)) / 100.0;
  if (t <= 0) badCode("naca6", code, "the thickness TT must be positive");
  // maximum-thickness station and leading-edge radius index of the family's 4-digit-
  // modified stand-in (the 6-series place maximum thickness aft of the 4-digit 0.3 and have
  // blunter noses as S grows; radius index 4.75: rho = 0.69 t^2)
  const double mStation[8] = {0, 0, 0, 0.35, 0.37, 0.40, 0.45, 0.48};
  const Modified4 form = modified4(mStation[S], 4.75, true);
  const Modified4 formOpen = modified4(mStation[S], 4.75, false);
  auto camber = aSeries ? std::function<MeanLinePoint(double)>([cl](double x) { return camberA08Modified(cl, x); })
                        : std::function<MeanLinePoint(double)>([cl](double x) { return camberA(1.0, cl, x); });
  return {"NACA " + code, camber,
          [form, formOpen, t](double x, bool closed) { return thicknessModified4(closed ? form : formOpen, x, t); }};
}

Airfoil build(const Parsed& p, const AirfoilOptions& o) {
  const int64_t n = o.pointsPerSide;
  if (n < 3) fail(ErrorKind::Value, "an airfoil needs at least 3 points per side, got " + std::to_string(n));
  if (n > 10000000) fail(ErrorKind::Value, "at most 10000000 points per side, got " + std::to_string(n));
  std::vector<double> ux(static_cast<size_t>(n)), uy(ux.size()), lx(ux.size()), ly(ux.size());
  for (int64_t k = 0; k < n; ++k) {
    const double x = k == n - 1 ? 1.0 : 0.5 * (1.0 - trig::cos(kPi * static_cast<double>(k) / static_cast<double>(n - 1)));
    const MeanLinePoint c = p.camber(x);
    const double yt = k == 0 ? 0.0 : p.thickness(x, o.closedTrailingEdge);
    const double th = trig::atan2(c.slope, 1.0);
    ux[static_cast<size_t>(k)] = x - yt * trig::sin(th);
    uy[static_cast<size_t>(k)] = c.y + yt * trig::cos(th);
    lx[static_cast<size_t>(k)] = x + yt * trig::sin(th);
    ly[static_cast<size_t>(k)] = c.y - yt * trig::cos(th);
  }
  Airfoil a;
  a.name = p.name;
  auto add = [&](double x, double y) { a.positions.insert(a.positions.end(), {x, y, 0.0}); };
  // upper side from the trailing edge to the leading edge, then the lower side back
  const bool shareTrailing = o.closedTrailingEdge;
  for (int64_t k = n - 1; k >= 0; --k) add(ux[static_cast<size_t>(k)], uy[static_cast<size_t>(k)]);
  for (int64_t k = 1; k < (shareTrailing ? n - 1 : n); ++k) add(lx[static_cast<size_t>(k)], ly[static_cast<size_t>(k)]);
  const auto N = static_cast<int64_t>(a.positions.size() / 3);
  for (int64_t v = 0; v < N; ++v) a.edges.insert(a.edges.end(), {v, (v + 1) % N});
  return a;
}

}  // namespace

Airfoil naca4(const std::string& code, const AirfoilOptions& o) { return build(parse4(code), o); }
Airfoil naca5(const std::string& code, const AirfoilOptions& o) { return build(parse5(code), o); }
Airfoil naca6(const std::string& code, const AirfoilOptions& o) { return build(parse6(code), o); }

MeanLinePoint nacaMeanLine(const std::string& series, const std::string& code, double x) {
  if (!(x >= 0.0 && x <= 1.0)) fail(ErrorKind::Value, "x must lie in [0, 1] (a fraction of the chord), got " + formatNumber(x));
  if (series == "naca4") return parse4(code).camber(x);
  if (series == "naca5") return parse5(code).camber(x);
  if (series == "naca6") return parse6(code).camber(x);
  fail(ErrorKind::Value, "unknown airfoil series \"" + series + "\" (naca4, naca5, naca6)");
}

}  // namespace tg::geom
