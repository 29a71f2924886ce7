// Ctrl-C during a solve: the first SIGINT asks the back end to stop at its next iteration (the
// last iterate is kept and reported as "interrupted"); a second one ends the process.
#pragma once

namespace lobatto {

bool interrupt_requested();

// Installs the SIGINT handler for its lifetime and restores the previous one afterwards.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

 private:
  void (*previous_)(int);
};

}  // namespace lobatto
