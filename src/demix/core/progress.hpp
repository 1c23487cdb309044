#pragma once
// A one-line progress report on stderr: stage, done/total, rate, ETA.
// Quiet when stderr is not a terminal, unless forced (--progress).
#include <chrono>
#include <cstddef>
#include <string>

namespace demix {

class Progress {
 public:
  /// Global switch set by the front end: -1 auto (terminal only), 0 off, 1 on.
  static void setMode(int mode);

  Progress(std::string stage, std::size_t total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Report `done` of `total`; redraws at most a few times a second.
  void update(std::size_t done);
  /// Change the expected total (work discovered on the way).
  void setTotal(std::size_t total) { total_ = total; }
  /// Final line with the elapsed time.
  void finish();

 private:
  void draw(bool final);
  std::string stage_;
  std::size_t total_;
  std::size_t done_ = 0;
  bool enabled_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_, lastDraw_;
};

}  // namespace demix
