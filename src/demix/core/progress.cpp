#include "demix/core/progress.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <cstdio>

namespace demix {

namespace {
int gMode = -1;
bool enabledNow() { return gMode == 1 || (gMode == -1 && isatty(STDERR_FILENO)); }
std::string seconds(double s) {
  if (s < 60) return fmt::format("{:.1f}s", s);
  if (s < 3600) return fmt::format("{}m{:02d}s", int(s) / 60, int(s) % 60);
  return fmt::format("{}h{:02d}m", int(s) / 3600, (int(s) / 60) % 60);
}
}  // namespace

void Progress::setMode(int mode) { gMode = mode; }

Progress::Progress(std::string stage, std::size_t total)
    : stage_(std::move(stage)), total_(total), enabled_(enabledNow()),
      start_(std::chrono::steady_clock::now()), lastDraw_(start_) {}

Progress::~Progress() { finish(); }

void Progress::update(std::size_t done) {
  done_ = done;
  if (!enabled_) return;
  auto now = std::chrono::steady_clock::now();
  if (now - lastDraw_ < std::chrono::milliseconds(250)) return;
  lastDraw_ = now;
  draw(false);
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (enabled_) draw(true);
}

void Progress::draw(bool final) {
  double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  double rate = elapsed > 0 ? done_ / elapsed : 0.0;
  std::string line;
  if (final) {
    line = fmt::format("[{}] {} done in {} ({:.0f}/s)", stage_, done_, seconds(elapsed), rate);
  } else if (total_ > 0) {
    double frac = double(done_) / double(total_);
    double eta = rate > 0 && done_ < total_ ? (total_ - done_) / rate : 0.0;
    line = fmt::format("[{}] {}/{} {:5.1f}%  {:.0f}/s  ETA {}", stage_, done_, total_,
                       100.0 * frac, rate, seconds(eta));
  } else {
    line = fmt::format("[{}] {}  {:.0f}/s", stage_, done_, rate);
  }
  // Terminal: redraw in place. Forced into a file/pipe: one line per report.
  bool tty = isatty(STDERR_FILENO);
  std::fprintf(stderr, tty ? "\r\033[K%s%s" : "%s%s", line.c_str(), (final || !tty) ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace demix
