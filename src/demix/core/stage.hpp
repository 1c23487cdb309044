#pragma once
// What demix is doing now, for the one message it gives when memory runs
// out: the stage ("padding the mesh") and the size guard's estimate of the
// job (packing/size_guard.hpp). Set from the main thread only.
#include <string>

namespace demix {

/// The stage while it lives; the one before it again after. Left by an
/// exception, the innermost one is remembered for the message.
class Stage {
 public:
  explicit Stage(std::string what);
  ~Stage();
  Stage(const Stage&) = delete;
  Stage& operator=(const Stage&) = delete;

 private:
  std::string before_;
  int exceptions_;  ///< in flight when it began
};

/// The size guard's estimate of the job's peak memory [B], and its limit.
void noteMemoryEstimate(double bytes, double limitBytes);

/// "out of memory while padding the mesh; the size guard estimated 2.1 GiB
/// for this job (limit 8 GiB, --max-memory), and the machine gave less".
std::string outOfMemoryMessage();

}  // namespace demix
