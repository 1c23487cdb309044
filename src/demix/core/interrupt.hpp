#pragma once
// SIGINT and SIGTERM end a run cleanly: the handler only raises a flag, and
// the long loops (time steps, padding passes) call checkInterrupt() between
// steps, which throws Interrupted. Unwinding then removes the staging
// folder, so nothing half-written is left behind.
#include <exception>
#include <string>

namespace demix {

/// Thrown by checkInterrupt() once a signal arrived; carries its number.
/// Not a runtime_error, so that no handler takes it for an instability.
class Interrupted : public std::exception {
 public:
  explicit Interrupted(int signal);
  int signal() const { return signal_; }
  const char* what() const noexcept override { return what_.c_str(); }

 private:
  int signal_;
  std::string what_;
};

/// Install the SIGINT / SIGTERM handlers. A second signal ends the process
/// at once (the default action), for a loop that never checks.
void installInterruptHandlers();
/// The signal received so far, or 0.
int pendingInterrupt();
/// Throws Interrupted if a signal arrived. Call between steps, never inside
/// a parallel region.
inline void checkInterrupt() {
  if (int s = pendingInterrupt()) throw Interrupted(s);
}

}  // namespace demix
