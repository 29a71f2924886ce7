// Ctrl-C during a solve: the first SIGINT (or SIGTERM, or SIGHUP) asks the back end to stop at its
// next iteration (the last iterate is kept and reported as "interrupted"); a second one ends the
// process.
#pragma once

namespace lobatto {

bool interrupt_requested();

// Installs the handlers for its lifetime and restores the previous ones afterwards.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

 private:
  void (*previous_[3])(int) = {nullptr, nullptr, nullptr};
};

}  // namespace lobatto
