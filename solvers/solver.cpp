#include "solvers/solver.h"

namespace lobatto {

std::string to_string(SolveStatus s) {
  switch (s) {
    case SolveStatus::optimal:
      return "optimal";
    case SolveStatus::acceptable:
      return "acceptable";
    case SolveStatus::infeasible:
      return "infeasible";
    case SolveStatus::iteration_limit:
      return "iteration_limit";
    case SolveStatus::time_limit:
      return "time_limit";
    case SolveStatus::interrupted:
      return "interrupted";
    case SolveStatus::failed:
      return "failed";
    case SolveStatus::refinement_not_met:
      return "refinement_not_met";
  }
  return "failed";
}

}  // namespace lobatto
