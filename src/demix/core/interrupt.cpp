#include "demix/core/interrupt.hpp"

#include <csignal>
#include <string>

namespace demix {

namespace {
volatile std::sig_atomic_t gSignal = 0;

extern "C" void onSignal(int s) {
  gSignal = s;
  std::signal(s, SIG_DFL);  // the next one is not caught
}

const char* name(int s) { return s == SIGINT ? "SIGINT" : s == SIGTERM ? "SIGTERM" : "a signal"; }
}  // namespace

Interrupted::Interrupted(int signal) : signal_(signal), what_(std::string("interrupted by ") + name(signal)) {}

void installInterruptHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int pendingInterrupt() { return int(gSignal); }

}  // namespace demix
