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
// A simulated time in the unit that suits the end time.
std::string simulated(double t, double end) {
  if (end < 1e-3) return fmt::format("t = {:.1f}/{:.1f} us", 1e6 * t, 1e6 * end);
  if (end < 1) return fmt::format("t = {:.2f}/{:.2f} ms", 1e3 * t, 1e3 * end);
  return fmt::format("t = {:.3f}/{:.3f} s", t, end);
}
}  // namespace

void Progress::setMode(int mode) { gMode = mode; }

Progress::Progress(std::string stage, std::size_t total, std::string unit)
    : stage_(std::move(stage)), unit_(std::move(unit)), total_(total), enabled_(enabledNow()), tty_(isatty(STDERR_FILENO)),
      start_(std::chrono::steady_clock::now()), lastDraw_(start_) {
  recent_.emplace_back(start_, 0);
}

Progress::~Progress() { finish(); }

void Progress::update(std::size_t done, double time) {
  done_ = done;
  time_ = time;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const auto every = tty_ ? std::chrono::milliseconds(250) : std::chrono::milliseconds(long(1000 * kPlainLineSeconds));
  if (now - lastDraw_ < every) return;
  lastDraw_ = now;
  recent_.emplace_back(now, done);
  while (recent_.size() > 2 && std::chrono::duration<double>(now - recent_[1].first).count() > kRateWindowSeconds)
    recent_.pop_front();
  draw(false);
}

void Progress::note(const std::string& text) {
  if (!enabled_) return;
  std::fprintf(stderr, tty_ && drawn_ ? "\r\033[K%s\n" : "%s\n", text.c_str());
  drawn_ = false;
  std::fflush(stderr);
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (enabled_) draw(true);
}

double Progress::recentRate() const {
  const auto& [then, doneThen] = recent_.front();
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - then).count();
  return dt > 0 && done_ >= doneThen ? double(done_ - doneThen) / dt : 0.0;
}

std::string Progress::line(bool final) const {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const std::string clock = time_ >= 0 && done_ > 0 && total_ > 0
                                ? "  " + simulated(time_, time_ * double(total_) / double(done_))
                                : "";
  if (final)
    return fmt::format("[{}] {} {} done in {} ({:.0f} {}/s){}", stage_, done_, unit_, seconds(elapsed),
                       elapsed > 0 ? done_ / elapsed : 0.0, unit_, clock);
  const double rate = recentRate();
  if (total_ == 0) return fmt::format("[{}] {} {}  {:.0f} {}/s{}", stage_, done_, unit_, rate, unit_, clock);
  const double eta = rate > 0 && done_ < total_ ? double(total_ - done_) / rate : 0.0;
  return fmt::format("[{}] {}/{} {} {:5.1f}%{}  {:.0f} {}/s  ETA {}", stage_, done_, total_, unit_,
                     100.0 * double(done_) / double(total_), clock, rate, unit_, seconds(eta));
}

void Progress::draw(bool final) {
  // Terminal: redraw in place. Forced into a file or pipe: plain lines.
  const std::string text = line(final);
  std::fprintf(stderr, tty_ ? "\r\033[K%s%s" : "%s%s", text.c_str(), (final || !tty_) ? "\n" : "");
  drawn_ = tty_ && !final;
  std::fflush(stderr);
}

}  // namespace demix
