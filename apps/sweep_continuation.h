// Where a sweep point starts when a neighbour has converged (docs/sweeps.md, "Continuation"):
// from the neighbour's whole solution (states, controls and, unless --no-warm-start, its
// multipliers), and, when that step is too large (the warm start does not converge, or needs
// more iterations than a cold solve along the chain took), by bisection: the point halfway
// between the two (numeric grid settings) first, from the neighbour, then the point from there,
// each half bisected once more if it too is too large.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "apps/sweep_plan.h"

namespace lobatto {

// A point's solve (with --refine, a refinement run); iteration_limit > 0: its first pass's
// back end stops after that many iterations (Ipopt's max_iter).
using PointSolve = std::function<SolveOutcome(const SolveRequest&, int iteration_limit)>;
using GridSettings = std::vector<std::pair<std::string, std::string>>;

struct ContinuationOutcome {
  std::optional<SolveOutcome> outcome;  // none: no warm start converged (the caller solves cold)
  std::string start;                    // "neighbour:<id>" or "bisection:<id>:<n>"
  std::string note;                     // how the attempts that did not converge ended
  int cold_iterations = 0;              // the neighbour's record's (0: unknown, no limit)
  int solves = 0, iterations = 0;       // every attempt's (a refinement's: all its passes')
  bool interrupted = false;
};

// Point i from point `neighbour` (converged, its solution.json and result.json written).
// Throws InputError when the neighbour's solution cannot be read.
ContinuationOutcome continue_from(const SweepPlan& plan, size_t i, size_t neighbour, const PointSolve& solve);

// The iterations of an outcome's first pass (a refinement's first, else the solve's).
int first_pass_iterations(const SolveOutcome& outcome);

// The settings halfway between a and b (the same keys in the same order): the mean of each pair
// of numbers that differ; none when a differing pair is not two numbers, or none differ.
std::optional<GridSettings> midway(const GridSettings& a, const GridSettings& b);

}  // namespace lobatto
