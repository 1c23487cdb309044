#pragma once
// The root search the strength identifications share: find x with
// f(x) = target by secant steps on log f against x (x is the log of the
// parameter or of 1 + it). The first step, and any step where the slope is
// flat or of the wrong sign, assumes f proportional to exp(x); steps are
// limited to a factor e^1.5.
#include <algorithm>

namespace demix {

class LogSecant {
 public:
  LogSecant(double x0, double logTarget, double minSlope = 0.05) : x_(x0), lt_(logTarget), minSlope_(minSlope) {}

  double x() const { return x_; }

  /// Move on from x() given log f(x()); returns the new x().
  double step(double logF) {
    double slope = 1;
    if (started_ && x_ != px_ && (logF - pf_) / (x_ - px_) > minSlope_) slope = (logF - pf_) / (x_ - px_);
    px_ = x_;
    pf_ = logF;
    started_ = true;
    x_ = std::clamp(x_ + (lt_ - logF) / slope, x_ - 1.5, x_ + 1.5);
    return x_;
  }

  /// The last step's log f and x (valid after one step).
  double previousX() const { return px_; }
  double previousLogF() const { return pf_; }

  /// Hold x() at or above a floor (a parameter's smallest allowed value).
  void floor(double lowest) { x_ = std::max(x_, lowest); }

 private:
  double x_, lt_, minSlope_;
  double px_ = 0, pf_ = 0;
  bool started_ = false;
};

}  // namespace demix
