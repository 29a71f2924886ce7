#include "apps/sweep_signals.h"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>

namespace lobatto {

namespace {

volatile sig_atomic_t interrupt_count = 0;
int wake_pipe[2] = {-1, -1};

extern "C" void on_signal(int sig) {
  const int saved = errno;
  if (sig == SIGINT) interrupt_count = interrupt_count + 1;
  if (wake_pipe[1] >= 0) {
    const char c = 0;
    [[maybe_unused]] auto n = write(wake_pipe[1], &c, 1);  // non-blocking: a full pipe already wakes
  }
  errno = saved;
}

}  // namespace

SweepSignals::SweepSignals() {
  interrupt_count = 0;
  if (pipe2(wake_pipe, O_CLOEXEC | O_NONBLOCK) != 0) wake_pipe[0] = wake_pipe[1] = -1;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, &old_int_);
  sa.sa_flags = SA_RESTART | SA_NOCLDSTOP;
  sigaction(SIGCHLD, &sa, &old_chld_);
}

SweepSignals::~SweepSignals() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGCHLD, &old_chld_, nullptr);
  for (int& fd : wake_pipe)
    if (fd >= 0) close(fd), fd = -1;
}

int SweepSignals::interrupts() const { return interrupt_count; }

void SweepSignals::wait(int milliseconds) {
  if (wake_pipe[0] < 0) {
    usleep(static_cast<useconds_t>(milliseconds) * 1000);
    return;
  }
  pollfd p{wake_pipe[0], POLLIN, 0};
  poll(&p, 1, milliseconds);
  char buf[64];
  while (read(wake_pipe[0], buf, sizeof buf) > 0) {
  }
}

}  // namespace lobatto
