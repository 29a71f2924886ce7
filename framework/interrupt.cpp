#include "framework/interrupt.h"

#include <csignal>
#include <unistd.h>

namespace lobatto {

namespace {
volatile std::sig_atomic_t requested = 0;
int depth = 0;  // scopes nest: only the outermost installs and resets

extern "C" void on_sigint(int) {
  if (requested) _exit(130);  // a second Ctrl-C: stop now
  requested = 1;
  const char msg[] = "\nlobatto: interrupted, stopping at the next iteration (Ctrl-C again to quit)\n";
  [[maybe_unused]] auto n = write(2, msg, sizeof msg - 1);
}
}  // namespace

bool interrupt_requested() { return requested != 0; }

InterruptScope::InterruptScope() : previous_(nullptr) {
  if (depth++ > 0) return;
  requested = 0;
  previous_ = std::signal(SIGINT, on_sigint);
}

InterruptScope::~InterruptScope() {
  if (--depth > 0) return;
  std::signal(SIGINT, previous_ == SIG_ERR || previous_ == nullptr ? SIG_DFL : previous_);
}

}  // namespace lobatto
