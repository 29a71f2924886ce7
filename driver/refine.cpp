#include "driver/refine.h"

#include <algorithm>
#include <cmath>

#include "framework/errors.h"

namespace lobatto {

RefineResult solve_refined(const SolveRequest& request, const RefineOptions& options,
                           const std::function<void(const RefinePass&)>& progress) {
  if (!(options.tolerance > 0)) throw InputError("the refinement tolerance must be positive");
  const ProblemInfo info = find_problem(request.problem);
  std::map<std::string, std::string> settings;
  Problem problem = build_problem(request, &settings);
  SolveRequest r = request;
  if (r.transcription.empty()) r.transcription = info.default_transcription;
  const int order = make_transcription(r.transcription)->order();
  RefineResult result;
  for (int pass = 0;; ++pass) {
    result.outcome = solve(problem, r);
    result.outcome.settings = settings;
    RefinePass rp;
    rp.pass = pass;
    rp.objective = result.outcome.objective;
    rp.seconds = result.outcome.result.wall_seconds;
    rp.iterations = result.outcome.result.iterations;
    rp.status = result.outcome.result.status;
    rp.segments = result.outcome.segments;
    std::vector<std::vector<double>> errors;
    bool met = true;
    for (int ip = 0; ip < problem.num_phases(); ++ip) {
      errors.push_back(segment_errors(problem, result.outcome.trajectory, ip));
      rp.max_error.push_back(*std::max_element(errors.back().begin(), errors.back().end()));
      met = met && rp.max_error.back() <= options.tolerance;
    }
    result.passes.push_back(rp);
    if (progress) progress(rp);
    result.met = met && result.outcome.converged();
    if (met || !result.outcome.converged() || pass >= options.max_passes) break;
    // Split each segment above the tolerance into enough pieces for the scheme's order
    // (local error ~ h^(order+1)), at least 2 and at most max_split.
    for (int ip = 0; ip < problem.num_phases(); ++ip) {
      const auto& old = problem.phase(ip).mesh_fractions();
      std::vector<double> mesh;
      for (size_t s = 0; s < old.size(); ++s) {
        const double e = errors[ip][s];
        int k = 1;
        if (!std::isfinite(e)) {
          k = options.max_split;  // the re-integration diverged: split as much as allowed
        } else if (e > options.tolerance) {
          const double pieces = std::ceil(std::pow(e / options.tolerance, 1.0 / (order + 1)));
          k = static_cast<int>(std::clamp(pieces, 2.0, static_cast<double>(options.max_split)));
        }
        for (int i = 0; i < k; ++i) mesh.push_back(old[s] / k);
      }
      problem.phase(ip).mesh(mesh);
    }
    r.guess = result.outcome.trajectory;
  }
  for (int ip = 0; ip < problem.num_phases(); ++ip) result.mesh.push_back(problem.phase(ip).mesh_fractions());
  return result;
}

}  // namespace lobatto
