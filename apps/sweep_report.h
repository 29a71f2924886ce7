// DIR/report.html of a sweep: its counts, sweep.csv as a table and the sweep's identity
// (sweep.json), one self-contained page (apps/html_report.h), rewritten at the end of every run.
#pragma once

#include <string>

#include "apps/sweep_ledger.h"
#include "apps/sweep_plan.h"

namespace lobatto {

// Writes plan.out/report.html (atomically) from plan.out/sweep.csv, after ledger.flush();
// returns its path.
std::string write_sweep_report(const SweepPlan& plan, const SweepLedger& ledger, bool interrupted);

}  // namespace lobatto
