#pragma once
// The smooth ramps of every imposed motion: a velocity that starts from
// rest along (1 - cos(pi t / T)) / 2 over T, then stays; or a displacement
// that goes from rest to rest over T.
#include <cmath>
#include <numbers>

namespace demix {

/// Distance travelled at unit final velocity after time t [s] (t <= 0: 0).
inline double rampTravel(double t, double ramp) {
  if (t <= 0) return 0.0;
  if (ramp <= 0) return t;
  if (t < ramp) return 0.5 * t - 0.5 * ramp / std::numbers::pi * std::sin(std::numbers::pi * t / ramp);
  return t - 0.5 * ramp;
}

/// From rest to rest: s(t / T) with s(x) = x - sin(2 pi x) / (2 pi), 0
/// before t = 0, 1 after T (at once if T <= 0).
inline double rampShape(double t, double ramp) {
  if (t <= 0) return 0.0;
  if (ramp <= 0 || t >= ramp) return 1.0;
  const double x = t / ramp;
  return x - std::sin(2 * std::numbers::pi * x) / (2 * std::numbers::pi);
}

}  // namespace demix
