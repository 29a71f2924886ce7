// A solution's multipliers, each with the place it belongs to, so that another solve of the same
// problem can start from them: on the same NLP row by row, on another mesh by interpolation
// along the phase (the warm starts of sweeps and refinement, docs/warm-starts.md).
#pragma once

#include <cmath>
#include <string>
#include <vector>

namespace lobatto {

// Where a row or a variable sits. A row of the whole problem (a boundary, a link, an integral
// constraint, a phase's times, a parameter) has no family and is carried by its name. A row of
// a function along a phase (its family: the defects of one state, one path constraint, one
// state's or control's bounds) has tau, its fraction of the phase, and is carried by
// interpolation: a density (a defect's multiplier, which estimates the costate) as it is, a
// point's share of an integral (a path row's or a bound's multiplier) by its weight. A row of one mesh's own
// (a control rate between two points) has a family and no tau: carried only to the same NLP.
struct MultiplierPlace {
  std::string phase;
  std::string family;
  double tau = NAN;
  bool density = false;
  // A share's weight: the quadrature weight of its point as a fraction of the phase (a
  // transcription's own weights, e.g. Simpson's 1:4:1); NaN: the spacing of the family's points.
  double weight = NAN;
  bool along_phase() const { return !family.empty() && std::isfinite(tau); }
};

struct SolutionMultipliers {
  struct Constraint {
    std::string name;
    double value = 0;  // Ipopt's sign: L = f + lambda^T g, for the problem as minimised
    MultiplierPlace place;
    bool defect = false;
  };
  struct Bound {
    std::string name;
    double lower = 0, upper = 0;  // both >= 0
    MultiplierPlace place;
  };
  std::vector<Constraint> constraints;
  std::vector<Bound> bounds;  // of the variables with a finite bound
  bool empty() const { return constraints.empty(); }
};

// Multipliers for the rows and variables of an NLP, as a back end takes them.
struct CarriedMultipliers {
  std::vector<double> lambda, bound_lower, bound_upper;
  // How each row was carried: the same NLP (every row by its index), or by name, by place, or
  // not at all (left 0).
  bool same_nlp = false;
  int by_name = 0, by_place = 0, missing = 0;
};

// The multipliers of a solution for the rows (names and places) and the variables (names and
// places; their bounds say which have multipliers) of another NLP of the same problem.
CarriedMultipliers carry_multipliers(const SolutionMultipliers& from,
                                     const std::vector<std::string>& row_names,
                                     const std::vector<MultiplierPlace>& row_places,
                                     const std::vector<std::string>& variable_names,
                                     const std::vector<MultiplierPlace>& variable_places);

}  // namespace lobatto
