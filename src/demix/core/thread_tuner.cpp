#include "demix/core/thread_tuner.hpp"

#include <algorithm>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace demix {

namespace {
bool chosenInLoop = false;
}  // namespace

void chooseThreadsInLoop(bool on) { chosenInLoop = on; }
bool threadsChosenInLoop() { return chosenInLoop; }

ThreadTuner::ThreadTuner(bool on) {
#ifdef _OPENMP
  most_ = omp_get_max_threads();
#else
  most_ = 1;
#endif
  threads_ = most_;
  on_ = on && most_ > 1;
}

ThreadTuner::~ThreadTuner() {
  if (on_) use(most_);
}

void ThreadTuner::use(int threads) {
  threads_ = threads;
#ifdef _OPENMP
  omp_set_num_threads(threads);
#endif
}

void ThreadTuner::stepTook(double seconds) {
  ++steps_;
  stepsOnOne_ += threads_ == 1;
  if (!on_) return;
  sum_ += seconds;
  if (++inWindow_ < kWindow) return;
  const double mean = sum_ / inWindow_;
  sum_ = 0, inWindow_ = 0;
  switch (phase_) {
    case Phase::TryMost:
      onMost_ = mean;
      use(1);
      phase_ = Phase::TryOne;
      break;
    case Phase::TryOne: {
      const int choice = mean < onMost_ ? 1 : most_;
      keep_ = choice == chosen_ ? std::min(2 * keep_, kMostKeepWindows) : kKeepWindows;
      chosen_ = choice;
      use(choice);
      phase_ = Phase::Keep;
      windows_ = 0;
      break;
    }
    case Phase::Keep:
      if (++windows_ < keep_) break;
      use(most_);
      phase_ = Phase::TryMost;
      break;
  }
}

}  // namespace demix
