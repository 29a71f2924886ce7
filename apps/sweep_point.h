// One sweep point in its own process. Ipopt with MUMPS is not thread-safe, and a crash in a
// solve (a signal, an abort) must cost one point, not the sweep: so every point is solved by a
// fork()ed child that writes DIR/points/<id>/{solution.json, <phase>.csv, solve.log} and then,
// last, result.json, and exits. The parent learns the outcome from the record (or the wait
// status, for a child that died).
#pragma once

#include <sys/types.h>

#include <optional>

#include "apps/sweep_plan.h"
#include "apps/sweep_record.h"

namespace lobatto {

// Forks the child that solves point i, warm-started from the solution.json of point
// `neighbour` when given (and, if that solve does not converge, once more from the problem's
// default guess). The child gets its own process group (a terminal's Ctrl-C reaches only the
// parent, which forwards one SIGINT) and dies with its parent (PR_SET_PDEATHSIG). Removes a
// stale result.json of the point first. Throws std::runtime_error when fork() fails.
pid_t start_point(const SweepPlan& plan, size_t i, const std::optional<size_t>& neighbour);

// The record of point i's child, which ended with `wait_status` after `seconds`: its
// result.json, or, when it died or exited without one, a "crashed" record (written there).
PointRecord finish_point(const SweepPlan& plan, size_t i, int wait_status, double seconds,
                         const std::optional<size_t>& neighbour);

}  // namespace lobatto
