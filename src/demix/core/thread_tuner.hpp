#pragma once
// The threads of the time loop, when the user did not choose them: every
// core, or one thread where that is faster. A shared machine (another busy
// process on the cores, a laptop on battery) or a small model makes the
// threads' barriers cost more than they save; a quiet machine and a large
// model want them all. The results are the same bits on any number of
// threads, so the loop may switch between steps: it times a window of steps
// on all the threads and one on a single thread, keeps the faster for the
// next kKeepWindows windows, and tries again; each trial that confirms the
// choice doubles the windows until the next, up to kMostKeepWindows, so
// that a quiet machine pays about 1 % of a long run (the beam's impact:
// 320 of 47,197 steps on one thread, docs/parallel.md).
#include <cstddef>

namespace demix {

/// Whether the loop chooses its threads (demix's command line sets this
/// when neither --threads nor OMP_NUM_THREADS is given).
void chooseThreadsInLoop(bool on);
bool threadsChosenInLoop();

class ThreadTuner {
 public:
  static constexpr int kWindow = 64;         // steps timed a trial
  static constexpr int kKeepWindows = 30;    // windows on the choice after the first trial
  static constexpr int kMostKeepWindows = 480;  // ... and at most, after trials that confirm it

  /// Tries the threads OpenMP would use now against one; off: it never
  /// changes them.
  explicit ThreadTuner(bool on);
  ~ThreadTuner();  // back to `most`, for what follows the loop
  ThreadTuner(const ThreadTuner&) = delete;
  ThreadTuner& operator=(const ThreadTuner&) = delete;

  /// After each step, its wall time [s].
  void stepTook(double seconds);
  int threads() const { return threads_; }  ///< now
  int most() const { return most_; }        ///< what it tries against one
  long stepsOnOne() const { return stepsOnOne_; }
  long steps() const { return steps_; }

 private:
  void use(int threads);
  enum class Phase { TryMost, TryOne, Keep };
  int most_, threads_;
  bool on_;
  Phase phase_ = Phase::TryMost;
  int inWindow_ = 0, windows_ = 0, keep_ = kKeepWindows, chosen_ = 0;
  double sum_ = 0, onMost_ = 0;
  long steps_ = 0, stepsOnOne_ = 0;
};

}  // namespace demix
