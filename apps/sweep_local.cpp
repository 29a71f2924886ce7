#include "apps/sweep_local.h"

#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <vector>

#include "apps/sweep_point.h"
#include "apps/sweep_progress.h"
#include "apps/sweep_report.h"
#include "apps/sweep_signals.h"

namespace lobatto {

namespace {
using Clock = std::chrono::steady_clock;

struct Running {
  pid_t pid;
  size_t index;
  std::optional<size_t> neighbour;
  Clock::time_point started;
};
}  // namespace

void report_skipped(const SweepPlan& plan, const SweepLedger& ledger) {
  if (ledger.skipped() > 0)
    std::fprintf(stderr, "sweep: skipped %zu of %zu points, finished by an earlier run in %s\n",
                 ledger.skipped(), ledger.total(), plan.out.c_str());
}

int report_sweep(const SweepPlan& plan, SweepLedger& ledger, bool interrupted) {
  ledger.flush();
  const size_t done = ledger.done(), failed = ledger.failed();
  std::printf("sweep          %zu points: %zu converged, %zu not converged, %zu not done%s\n", ledger.total(),
              done - failed, failed, ledger.total() - done, interrupted ? " (interrupted)" : "");
  std::printf("written        %s/sweep.csv\n", plan.out.c_str());
  std::printf("written        %s\n", write_sweep_report(plan, ledger, interrupted).c_str());
  return ledger.all_converged() && !interrupted ? 0 : 1;
}

int run_sweep_local(const SweepPlan& plan, int jobs) {
  SweepLedger ledger(plan);
  report_skipped(plan, ledger);
  SweepSignals signals;
  SweepProgress progress(ledger.total(), ledger.done());
  std::vector<size_t> waiting = ledger.todo();
  std::vector<Running> running;
  int interrupts_handled = 0;
  bool changed = true;  // the progress line is due
  while (true) {
    const int interrupts = signals.interrupts();
    if (interrupts > interrupts_handled) {
      for (const auto& r : running) kill(r.pid, interrupts_handled == 0 ? SIGINT : SIGKILL);
      interrupts_handled = interrupts;
    }
    while (interrupts == 0 && running.size() < static_cast<size_t>(jobs) && !waiting.empty()) {
      std::vector<size_t> busy;
      for (const auto& r : running) busy.push_back(r.index);
      const size_t k = ledger.pick(waiting, busy);
      const size_t i = waiting[k];
      waiting.erase(waiting.begin() + static_cast<std::ptrdiff_t>(k));
      const auto neighbour = ledger.neighbour_for(i);
      running.push_back({start_point(plan, i, neighbour), i, neighbour, Clock::now()});
    }
    if (changed) progress.update(ledger.done(), ledger.failed(), running.size());
    changed = false;
    if (running.empty()) break;
    for (size_t k = 0; k < running.size();) {
      int status = 0;
      if (waitpid(running[k].pid, &status, WNOHANG) != running[k].pid) {
        ++k;
        continue;
      }
      const Running r = running[k];
      running.erase(running.begin() + k);
      const double seconds = std::chrono::duration<double>(Clock::now() - r.started).count();
      ledger.record(r.index, finish_point(plan, r.index, status, seconds, r.neighbour));
      changed = true;
    }
    if (!changed) signals.wait(1000);  // a SIGCHLD or SIGINT wakes it at once
  }
  progress.finish();
  return report_sweep(plan, ledger, interrupts_handled > 0);
}

}  // namespace lobatto
