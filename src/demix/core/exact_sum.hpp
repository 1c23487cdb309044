#pragma once
// An exact sum of doubles: every term is added without rounding into a
// fixed-point number that spans the whole range of doubles (2^-1074 to
// 2^1024), and rounded once when read. The result depends on the terms
// only, never on their order or grouping: so on any number of threads and
// of processes, where each sums its part and the parts are merged (an
// integer sum, exact as well).
#include <array>
#include <cstdint>
#include <cstring>

namespace demix {

class ExactSum {
 public:
  /// 32 bits a limb, from bit 2^-1074 up, with room for the carries.
  static constexpr int kLimbs = 68;
  using Limbs = std::array<std::int64_t, kLimbs>;

  ExactSum() = default;
  ExactSum(double x) { add(x); }  // NOLINT: a double is a sum of one term

  void add(double x) {
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    const int biased = int((bits >> 52) & 0x7ff);
    std::uint64_t mantissa = bits & ((std::uint64_t(1) << 52) - 1);
    if (biased == 0x7ff) {  // inf and NaN: what a double sum gives, in any order
      special_ += x;
      return;
    }
    if (biased == 0 && mantissa == 0) return;  // +-0
    int bit = 0;  // x = +-mantissa 2^(bit - 1074)
    if (biased > 0) {
      mantissa |= std::uint64_t(1) << 52;
      bit = biased - 1;
    }
    const unsigned __int128 shifted = static_cast<unsigned __int128>(mantissa) << (bit & 31);
    const int q = bit >> 5;
    const std::int64_t lo = std::int64_t(std::uint64_t(shifted) & 0xffffffffu);
    const std::int64_t mid = std::int64_t(std::uint64_t(shifted >> 32) & 0xffffffffu);
    const std::int64_t hi = std::int64_t(std::uint64_t(shifted >> 64));
    if (bits >> 63) limb_[q] -= lo, limb_[q + 1] -= mid, limb_[q + 2] -= hi;
    else limb_[q] += lo, limb_[q + 1] += mid, limb_[q + 2] += hi;
    if (++pending_ == kCarryEvery) normalise();
  }
  void add(const ExactSum& o) {
    ExactSum b = o;
    b.normalise();
    normalise();
    for (int k = 0; k < kLimbs; ++k) limb_[k] += b.limb_[k];
    special_ += b.special_;
    pending_ = 1;
  }
  /// Minus this sum, exactly.
  ExactSum& negate() {
    for (auto& limb : limb_) limb = -limb;
    special_ = -special_;
    return *this;
  }
  ExactSum& operator+=(double x) { add(x); return *this; }
  ExactSum& operator+=(const ExactSum& o) { add(o); return *this; }

  /// The sum rounded to a double (within an ulp; a function of the exact value alone).
  double value() const;

  /// Carries propagated: every limb but the last in [0, 2^32), the last
  /// signed. The one form of a value, for sending and merging.
  void normalise();
  const Limbs& limbs() const { return limb_; }
  Limbs& limbs() { return limb_; }
  double& special() { return special_; }
  double special() const { return special_; }

 private:
  static constexpr int kCarryEvery = 1 << 29;  // adds of < 2^32 a limb before an int64 could overflow
  Limbs limb_{};
  double special_ = 0;
  int pending_ = 0;
};

}  // namespace demix
