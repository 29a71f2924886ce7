// SIGINT and SIGCHLD for the process that hands out sweep points, for its lifetime: each
// signal counts and wakes wait() (a self-pipe, so none is lost between a check and the wait).
#pragma once

#include <signal.h>

namespace lobatto {

class SweepSignals {
 public:
  SweepSignals();
  ~SweepSignals();
  SweepSignals(const SweepSignals&) = delete;
  SweepSignals& operator=(const SweepSignals&) = delete;

  int interrupts() const;  // SIGINTs received so far
  // Sleeps until a signal arrives or `milliseconds` pass.
  void wait(int milliseconds);

 private:
  struct sigaction old_int_, old_chld_;
};

}  // namespace lobatto
