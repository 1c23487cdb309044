#include "demix/core/stage.hpp"

#include <fmt/core.h>

#include <exception>
#include <utility>

namespace demix {

namespace {
std::string current;  // "" outside any stage
std::string failedIn;  // the innermost stage an exception left
double estimate = 0, limit = 0;
}  // namespace

Stage::Stage(std::string what)
    : before_(std::exchange(current, std::move(what))), exceptions_(std::uncaught_exceptions()) {}
Stage::~Stage() {
  if (std::uncaught_exceptions() > exceptions_ && failedIn.empty()) failedIn = current;
  current = std::move(before_);
}

void noteMemoryEstimate(double bytes, double limitBytes) {
  estimate = bytes;
  limit = limitBytes;
}

std::string outOfMemoryMessage() {
  const std::string& stage = failedIn.empty() ? current : failedIn;
  std::string m = "out of memory" + (stage.empty() ? std::string() : " while " + stage);
  if (estimate > 0)
    m += fmt::format("; the size guard estimated {:.2g} GiB for this job (limit {:.3g} GiB, --max-memory), and the "
                     "machine or its limits (ulimit -v, a container's) gave less",
                     estimate / (1 << 30), limit / (1 << 30));
  else
    m += "; the machine or its limits (ulimit -v, a container's) gave less than the job needs";
  return m + ": free memory, or make the job smaller (a coarser packing, a smaller structure)";
}

}  // namespace demix
