// What a sweep solves, fixed before the first solve: the base request (problem, case, --set,
// transcription, solver, segments, options), the grid and its points, and the output folder.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/sweep_grid.h"
#include "driver/refine.h"
#include "driver/solve.h"

namespace lobatto {

struct SweepPlan {
  SolveRequest base;
  RefineOptions refine{0.0};  // tolerance 0: no refinement (solve() as is)
  std::vector<GridAxis> axes;
  std::vector<GridPoint> points;
  std::string out = ".";

  // The base request with point i's grid settings added.
  SolveRequest request(size_t i) const;
  std::string point_dir(size_t i) const { return out + "/points/" + points[i].id; }
  std::string solution_path(size_t i) const { return point_dir(i) + "/solution.json"; }
  std::string record_path(size_t i) const { return point_dir(i) + "/result.json"; }
  std::vector<std::string> keys() const;
  // Everything but the grid's values ("lobatto-sweep/1"): stored as DIR/sweep.json, so a rerun
  // in the same folder with another problem, transcription, ... is refused instead of mixing
  // results. The values may change (an extended grid reuses the finished points).
  nlohmann::json identity() const;
  // A checksum of identity(): every point's record carries it, so records of another sweep (one
  // whose sweep.json was deleted, other options) are redone, not adopted.
  std::string identity_hash() const;
};

// The plan of `base` over `grid_specs` (the --grid values), with every point's request checked
// by validate() before anything runs: a bad key or value is an InputError naming the point.
SweepPlan make_plan(const SolveRequest& base, const std::vector<std::string>& grid_specs,
                    const std::string& out);

}  // namespace lobatto
