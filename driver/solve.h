// One solve by names: problem (+ case and settings) -> transcription -> scaled NLP -> back end
// -> trajectory -> verification. The CLI, the benchmarks and the tests all go through here.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "framework/dense_output.h"
#include "framework/problem_registry.h"
#include "framework/propagate.h"
#include "solvers/solver_registry.h"
#include "transcriptions/transcription_registry.h"

namespace lobatto {

struct SolveRequest {
  std::string problem;
  std::string case_name;                                      // empty: none
  std::vector<std::pair<std::string, std::string>> settings;  // on top of the case
  std::string transcription;                                  // empty: the problem's default
  std::string solver = "ipopt";
  std::vector<int> segments;  // one value for every phase, or one per phase; empty: the problem's
  // Segment degrees (radau): one value for every phase or one per phase, 0 for the transcription's
  // default (--segments N:D); empty: the defaults.
  std::vector<int> degrees;
  std::vector<std::vector<double>> mesh;       // segment fractions per phase (overrides segments)
  std::vector<std::vector<int>> mesh_degrees;  // degree per segment per phase, with the mesh; may be empty
  SolverOptions solver_options;
  bool scaling = true;
  bool verify = true;
  std::optional<Trajectory> guess;
  // A warm start's multipliers (of a solution of the same problem, on any mesh): with a back end
  // that takes them (Solver::takes_multipliers), the solve starts from them, carried to this NLP
  // (framework/multipliers.h), with the back end's warm-start options. Used with a guess.
  std::optional<SolutionMultipliers> start_multipliers;
  std::string presolve;  // "" (none) or "ceres-feasibility": applied to the scaled starting point
  int threads = 1;       // for the per-point evaluations (0: all hardware threads); see TranscribedNlp
  int dense = 0;         // dense output's samples per segment (framework/dense_output.h); 0: each phase's own

  double max_memory = 0;  // bytes the NLP may take (estimated from the mesh); 0: the memory available now
};

struct SolveOutcome {
  SolveRequest request;
  std::string transcription;
  std::map<std::string, std::string> settings;  // effective values
  Problem problem;
  NlpResult result;
  Trajectory trajectory;
  double objective = 0;  // in the problem's own sense (maximised values are positive)
  int variables = 0, constraints = 0, jacobian_nonzeros = 0, hessian_nonzeros = 0;
  std::vector<int> segments;
  std::vector<Violation> worst;  // the five largest violations, by name
  // Not converged: the first five values or derivatives that are not finite, at the last iterate
  // (or, with none there, at the starting point), by name.
  std::vector<NonFinite> non_finite;
  std::vector<PhaseVerification> verification;      // with the simulated trajectory of each phase
  std::vector<LinkVerification> link_verification;  // each link after the re-integration
  // Each phase sampled from its interpolants (request.dense per segment, and at every point).
  std::vector<PhaseTrajectory> dense;
  // The multipliers of the rows other than the defects (boundary, path, link, parameter rows),
  // by the names of the diagnostics, for the problem as minimised (Ipopt's sign: L = J + g'lambda).
  struct Multiplier {
    std::string name;
    double value = 0;
  };
  std::vector<Multiplier> multipliers;
  // The multipliers of the bounds of every variable with a finite bound (both >= 0, in Ipopt's
  // sense); none from a back end without them.
  struct BoundMultiplier {
    std::string name;
    double lower = 0, upper = 0;
  };
  std::vector<BoundMultiplier> bound_multipliers;
  // Every multiplier with its place (the defects' too), for a warm start of another solve.
  SolutionMultipliers solution_multipliers;
  // How the multipliers of request.start_multipliers reached this NLP ("" without them), e.g.
  // "the same NLP" or "by place 812, by name 6, not carried 0".
  std::string warm_start;
  double presolve_violation_before = -1, presolve_violation_after = -1;  // scaled; -1: no presolve
  // Whether the driver's watch stopped the solve, stalled with a phase time on its window's edge
  // (periodic_edge_watch in solve.cpp); solve() then shifts the times a period and re-solves.
  bool stalled_on_window_edge = false;
  // A refined solve's record (driver/refine.h): every pass, and whether the last met the tolerance.
  struct RefinementPass {
    int pass = 0;
    std::vector<int> segments;      // per phase
    std::vector<double> max_error;  // per phase
    double objective = 0, seconds = 0;
    int iterations = 0;
    SolveStatus status = SolveStatus::failed;
  };
  struct Refinement {
    double tolerance = 0;
    int max_passes = 0;
    bool met = false;
    std::vector<RefinementPass> passes;
  };
  std::optional<Refinement> refinement;
  nlohmann::json summary = nlohmann::json::object();
  bool converged() const { return result.status == SolveStatus::optimal; }
};

// Builds the problem of a request (case, settings, segments), validating everything first.
Problem build_problem(const SolveRequest& request, std::map<std::string, std::string>* effective = nullptr);
// Checks every name and value of a request without solving; throws InputError.
void validate(const SolveRequest& request);
// The memory an NLP of the request's mesh would take, estimated before it is built from its size
// per segment (measured on one- and two-segment copies of each phase) and the back end.
struct NlpSizeEstimate {
  double variables = 0, jacobian_nonzeros = 0, hessian_nonzeros = 0, bytes = 0;
};
NlpSizeEstimate estimate_nlp_size(const Problem& problem, const std::string& transcription,
                                  const std::string& solver);
// MemAvailable of /proc/meminfo, or the address-space limit when that is lower (bytes).
double available_memory();
//
// Periodic controls (VariableSpec::period): when a solution has one on a bound (or a guess has
// one outside them, once unwrapped), that phase's bounds of it are widened by one period on each
// side and the problem re-solved from the unwrapped solution. Periodic time (Phase::time_period,
// declared by every phase): when a solution has a phase's initial or final time on a bound of its
// window (within a thousandth of the period), all its times are shifted by one period (each
// phase's own) away from that bound, if the shifted times fit every window, and the problem
// re-solved from there. At most three re-solves in all; the outcome's message says what was done.
SolveOutcome solve(const SolveRequest& request);
// The same for a problem built in code (the request's problem/case/settings only label it).
SolveOutcome solve(Problem problem, const SolveRequest& request);

}  // namespace lobatto
