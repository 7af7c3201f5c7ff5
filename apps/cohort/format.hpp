#pragma once
// Numbers as a person reads them in the terminal: a few significant digits, no binary noise
// (-0.7000000000000001 -> -0.7), times on the step's grid. The data files keep full precision;
// this is for what the commands print only.

#include <cmath>
#include <cstdio>
#include <string>

namespace cohort::cli {

// `v` with `digits` significant digits (default 3), trailing zeros dropped, no exponent between
// 1e-4 and 1e6; -0 prints as 0.
inline std::string sig(double v, int digits = 3) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  if (v == 0.0) return "0";
  char buffer[64];
  const double a = std::fabs(v);
  if (a >= 1e-4 && a < 1e6) {
    // Digits after the point so that `digits` significant ones show (none past the units).
    const int magnitude = static_cast<int>(std::floor(std::log10(a)));
    const int decimals = std::max(0, digits - 1 - magnitude);
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
    std::string s(buffer);
    if (s.find('.') != std::string::npos) {
      while (s.back() == '0') s.pop_back();
      if (s.back() == '.') s.pop_back();
    }
    if (s == "-0") return "0";
    return s;
  }
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
  return buffer;
}

// Digits after the point that `dt` needs (0.05 -> 2, 0.001 -> 3, 1 -> 0), at most 9.
inline int step_decimals(double dt) {
  for (int d = 0; d < 9; ++d) {
    const double scaled = dt * std::pow(10.0, d);
    if (std::fabs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled)) return d;
  }
  return 9;
}

// A time on the step grid of `dt`: 0.35000000000000003 with dt = 0.05 -> "0.35".
inline std::string step_time(double t, double dt) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", step_decimals(dt), t);
  std::string s(buffer);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  return s == "-0" ? "0" : s;
}

}  // namespace cohort::cli
