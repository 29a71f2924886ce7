#include "apps/sweep_progress.h"

#include <unistd.h>

#include <cstdio>
#include <string>

namespace lobatto {

namespace {

std::string clock_text(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char b[32];
  if (s >= 3600)
    std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(b, sizeof b, "%ld:%02ld", s / 60, s % 60);
  return b;
}

}  // namespace

SweepProgress::SweepProgress(size_t total, size_t already_done)
    : total_(total),
      already_done_(already_done),
      terminal_(isatty(2)),
      started_(std::chrono::steady_clock::now()) {}

void SweepProgress::update(size_t done, size_t failed, size_t running) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  const size_t this_run = done > already_done_ ? done - already_done_ : 0;
  // This run's rate so far (it already reflects how many points run at once).
  std::string left = "?";
  if (done >= total_)
    left = clock_text(0);
  else if (this_run > 0)
    left = clock_text(elapsed / double(this_run) * double(total_ - done)).insert(0, 1, '~');
  char line[200];
  std::snprintf(line, sizeof line, "sweep: %zu/%zu done, %zu failed, %zu running, %s elapsed, %s left", done,
                total_, failed, running, clock_text(elapsed).c_str(), left.c_str());
  if (terminal_)
    std::fprintf(stderr, "\r%s\033[K", line);
  else
    std::fprintf(stderr, "%s\n", line);
  std::fflush(stderr);
  drawn_ = true;
}

void SweepProgress::finish() {
  if (terminal_ && drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

}  // namespace lobatto
