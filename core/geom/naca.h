// NACA airfoils of unit chord, leading edge at the origin, chord along +x (docs/naca.md
// has the formulas and their sources).
//
// Each generator samples the mean line at n cosine-spaced stations x_k = (1 - cos(pi k /
// (n - 1))) / 2 and adds the half-thickness y_t(x) perpendicular to it (x_u = x - y_t
// sin(theta), y_u = y_c + y_t cos(theta), and the mirror for the lower side, theta =
// atan(dy_c/dx)). The result is one closed loop: from the trailing edge over the upper
// side to the leading edge and back under the lower side. A closed trailing edge (the
// default) ends both sides in one node at (1, 0); an open one keeps the formula's finite
// trailing-edge thickness and closes the loop with a straight edge.
//
// Codes: "MPTT" for naca4 (e.g. "2412"), "LPQTT" for naca5 ("23012", reflexed "23112"),
// for naca6 "6S-LTT", "6S(R)-LTT", "6SLTT" or "6SA LTT" forms ("63-212", "64A010",
// "63A012", "65(2)-415": S the minimum-pressure station in tenths, L the design lift
// coefficient in tenths, TT the thickness in percent; the (R) low-drag range is accepted
// and not used). An unknown or malformed code is GeomError(Value).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace tg::geom {

struct Airfoil {
  std::vector<double> positions;  // [N, 3], z = 0
  std::vector<int64_t> edges;     // [N, 2] closed loop
  std::string name;               // "NACA 2412"
};

struct AirfoilOptions {
  int64_t pointsPerSide = 100;    // n >= 3 stations from leading to trailing edge
  bool closedTrailingEdge = true;
};

Airfoil naca4(const std::string& code, const AirfoilOptions& options);
Airfoil naca5(const std::string& code, const AirfoilOptions& options);
Airfoil naca6(const std::string& code, const AirfoilOptions& options);

// The analytic mean line y_c(x) and its slope for the same codes (x in [0, 1]): what the
// generators use, and what mean-camber extraction is validated against.
struct MeanLinePoint {
  double y = 0, slope = 0;
};
MeanLinePoint nacaMeanLine(const std::string& series, const std::string& code, double x);

}  // namespace tg::geom
