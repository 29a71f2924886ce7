// `lobatto sweep` on one machine: at most `jobs` point processes at once (apps/sweep_point.h),
// each point handed out when a slot frees, warm-started from the nearest converged point.
#pragma once

#include "apps/sweep_ledger.h"
#include "apps/sweep_plan.h"

namespace lobatto {

// Solves every unfinished point of the plan; returns the exit code (0 every point converged,
// 1 otherwise or interrupted). Ctrl-C: no new points, one SIGINT forwarded to each running
// point (which then writes its last iterate as "interrupted"); a second one kills them.
int run_sweep_local(const SweepPlan& plan, int jobs);

// The closing lines on stdout (counts, the CSV) and the exit code, shared with the MPI mode.
int report_sweep(const SweepPlan& plan, SweepLedger& ledger, bool interrupted);
// "skipped N finished points" on stderr, when a rerun found some.
void report_skipped(const SweepPlan& plan, const SweepLedger& ledger);

}  // namespace lobatto
