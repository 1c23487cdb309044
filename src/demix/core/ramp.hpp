#pragma once
// The smooth start of every imposed motion: velocity from rest along
// (1 - cos(pi t / T)) / 2 over the ramp T, then constant.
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

}  // namespace demix
