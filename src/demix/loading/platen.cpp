#include "demix/loading/platen.hpp"

#include <cmath>
#include <numbers>

namespace demix {

double Platen::travel(double t) const {
  const double T = ramp;
  if (T <= 0) return t;
  if (t < T) return 0.5 * t - 0.5 * T / std::numbers::pi * std::sin(std::numbers::pi * t / T);
  return t - 0.5 * T;
}

}  // namespace demix
