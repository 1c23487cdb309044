#include "demix/core/exact_sum.hpp"

#include <algorithm>
#include <cmath>

namespace demix {

void ExactSum::normalise() {
  for (int k = 0; k + 1 < kLimbs; ++k) {
    const std::int64_t carry = limb_[k] >> 32;  // floor division by 2^32
    limb_[k] -= carry * (std::int64_t(1) << 32);
    limb_[k + 1] += carry;
  }
  pending_ = 0;
}

double ExactSum::value() const {
  if (special_ != 0 || std::isnan(special_)) return special_;
  ExactSum s = *this;
  s.normalise();
  double sign = 1;
  if (s.limb_[kLimbs - 1] < 0) {  // |value|: every limb negated, the carries again
    for (std::int64_t& l : s.limb_) l = -l;
    s.normalise();
    sign = -1;
  }
  int top = kLimbs - 1;
  while (top >= 0 && s.limb_[top] == 0) --top;
  if (top < 0) return 0.0;
  // The three highest limbs hold 65 or more significant bits: each is exact
  // as a double, and their sum, smallest first, is within an ulp.
  double r = 0;
  for (int k = std::max(0, top - 2); k <= top; ++k) r += std::ldexp(double(s.limb_[k]), 32 * k - 1074);
  return sign * r;
}

}  // namespace demix
