// The sweep's progress line on stderr: points done of total, failed, running, elapsed and an
// estimate of the time left, refreshed as points finish. On a terminal one line is redrawn
// (\r); otherwise (a log, a batch job) every update is its own line.
#pragma once

#include <chrono>
#include <cstddef>

namespace lobatto {

class SweepProgress {
 public:
  // `already_done` points were finished before this run and do not count towards the rate.
  SweepProgress(size_t total, size_t already_done);
  void update(size_t done, size_t failed, size_t running);
  void finish();  // ends a redrawn line

 private:
  size_t total_, already_done_;
  bool terminal_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point started_;
};

}  // namespace lobatto
