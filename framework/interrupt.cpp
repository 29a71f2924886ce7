#include "framework/interrupt.h"

#include <unistd.h>

#include <csignal>
#include <iterator>

namespace lobatto {

namespace {
volatile std::sig_atomic_t requested = 0;
int depth = 0;  // scopes nest: only the outermost installs and resets

// SIGINT (Ctrl-C), SIGTERM (kill, a batch system's time limit) and SIGHUP (a closed terminal) all
// keep the last iterate: stop at the next iteration, write it, exit 1.
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

extern "C" void on_interrupt_signal(int sig) {
  if (requested) _exit(128 + sig);  // a second signal: stop now
  requested = 1;
  const char msg[] = "\nlobatto: interrupted, stopping at the next iteration (Ctrl-C again to quit)\n";
  [[maybe_unused]] auto n = write(2, msg, sizeof msg - 1);
}
}  // namespace

bool interrupt_requested() { return requested != 0; }

InterruptScope::InterruptScope() {
  if (depth++ > 0) return;
  requested = 0;
  for (size_t k = 0; k < std::size(kSignals); ++k)
    previous_[k] = std::signal(kSignals[k], on_interrupt_signal);
}

InterruptScope::~InterruptScope() {
  if (--depth > 0) return;
  for (size_t k = 0; k < std::size(kSignals); ++k)
    std::signal(kSignals[k], previous_[k] == SIG_ERR || previous_[k] == nullptr ? SIG_DFL : previous_[k]);
}

}  // namespace lobatto
