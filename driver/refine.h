// Mesh refinement: solve, estimate each segment's local error by re-integration, refine the
// segments above the tolerance, re-solve warm-started from the interpolated previous solution,
// until every segment meets the tolerance or the passes run out. A transcription of fixed degree
// splits segments (h); one of a degree per segment (radau) raises the degree of a segment where
// that is predicted to suffice and splits it otherwise (after the ph method of Patterson, Hager &
// Rao 2015; docs/transcriptions.md).
#pragma once

#include <functional>

#include "driver/solve.h"

namespace lobatto {

struct RefineOptions {
  double tolerance = 1e-8;  // on |error| / (1 + max |x|) per segment (see segment_errors)
  int max_passes = 6;       // re-solves after the first
  int max_split = 4;        // pieces a segment is split into, at most (h refinement)
  // Degrees for a transcription of a degree per segment: a split segment's pieces keep its degree
  // (at least min_degree); a degree is raised up to max_degree.
  int min_degree = 3, max_degree = 14;
  // Each pass after the first starts from the one before's multipliers (with the back end's
  // warm-start options), not from its states and controls alone.
  bool warm_start = true;
  // Also required, when positive: the objective changed by at most this much (relative to
  // 1 + |J|) from the pass before. While it has not, a pass whose segments all meet the
  // tolerance still refines: the segments above a tenth of it, or all of them.
  double objective_tolerance = 0;
  // When positive, the first pass stops after this many Ipopt iterations (max_iter), as a sweep's
  // warm start does that is not worth more than a cold solve (apps/sweep_continuation.h).
  int first_pass_max_iter = 0;
};

// A pass as solution.json records it (SolveOutcome::RefinementPass), with its mesh.
struct RefinePass : SolveOutcome::RefinementPass {
  std::vector<std::vector<double>> mesh;  // per phase: segment fractions
  std::vector<std::vector<int>> degrees;  // per phase and segment (a transcription of a degree per segment)
  int variables = 0;
};

// The outcome of the last pass, with outcome.refinement the record of every pass. A last pass
// that solved to optimality with some segment still above the tolerance has the status
// refinement_not_met: not converged (exit 1), and not written over a converged solution.
struct RefineResult {
  SolveOutcome outcome;  // of the last pass
  std::vector<RefinePass> passes;
  bool met = false;                       // every segment within the tolerance
  std::vector<std::vector<double>> mesh;  // final segment fractions per phase
  std::vector<std::vector<int>> degrees;  // final degree per segment per phase (empty: fixed degree)
};

RefineResult solve_refined(const SolveRequest& request, const RefineOptions& options,
                           const std::function<void(const RefinePass&)>& progress = {});

}  // namespace lobatto
