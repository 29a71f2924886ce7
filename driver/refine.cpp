#include "driver/refine.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "framework/errors.h"
#include "transcriptions/collocation_scheme.h"

namespace lobatto {

namespace {

// The ph rule for one segment of degree n and error e above tol: the degree that the error's
// decay (about a factor n per degree) predicts meets tol, if at most max_degree and the segment
// is smooth; otherwise pieces of the same degree (at least min_degree), as many as its order
// predicts meet tol (error ~ h^(n+1)), 2 to max_split. A segment whose last raise of degree cut
// its error by less than the square root of the predicted factor is taken not to be smooth
// there. Returns (pieces, degree).
std::pair<int, int> ph_refinement(int n, double e, double error_before_raise, const RefineOptions& o) {
  const int split_degree = std::max(n, o.min_degree);
  const int most = std::max(o.max_split, 2);
  if (!std::isfinite(e)) return {most, split_degree};
  const double base = std::max(n, 2);
  const int more = std::max(1, static_cast<int>(std::ceil(std::log(e / o.tolerance) / std::log(base))));
  const int wanted = n + more;
  const bool smooth =
      !(error_before_raise > 0) || error_before_raise / e >= std::sqrt(error_before_raise / o.tolerance);
  if (wanted <= o.max_degree && smooth) return {1, wanted};
  const double pieces = std::ceil(std::pow(e / o.tolerance, 1.0 / (n + 1)));
  return {static_cast<int>(std::clamp(pieces, 2.0, static_cast<double>(most))), split_degree};
}

std::vector<int> degrees_of(const PhaseTrajectory& p) {
  std::vector<int> d;
  for (const auto& seg : p.segments) d.push_back(seg.last - seg.first);
  return d;
}

}  // namespace

RefineResult solve_refined(const SolveRequest& request, const RefineOptions& options,
                           const std::function<void(const RefinePass&)>& progress) {
  if (!(options.tolerance > 0)) throw InputError("the refinement tolerance must be positive");
  const ProblemInfo info = find_problem(request.problem);
  std::map<std::string, std::string> settings;
  Problem problem = build_problem(request, &settings);
  SolveRequest r = request;
  if (r.transcription.empty()) r.transcription = info.default_transcription;
  const auto transcription = make_transcription(r.transcription);
  const int order = transcription->order();
  const bool by_degree = transcription->default_degree() > 0;
  if (by_degree && !(1 <= options.min_degree && options.min_degree <= options.max_degree &&
                     options.max_degree <= kMaxRadauDegree))
    throw InputError("refinement degrees must satisfy 1 <= min <= max <= " + std::to_string(kMaxRadauDegree));
  RefineResult result;
  // Per phase and segment: its error before its degree was raised in the last pass (0: not raised).
  std::vector<std::vector<double>> raised_from(problem.num_phases());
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
    rp.variables = result.outcome.variables;
    for (int ip = 0; ip < problem.num_phases(); ++ip) rp.mesh.push_back(problem.phase(ip).mesh_fractions());
    if (by_degree)
      for (const auto& p : result.outcome.trajectory.phases) rp.degrees.push_back(degrees_of(p));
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
    for (int ip = 0; by_degree && ip < problem.num_phases(); ++ip) {
      const auto& old = problem.phase(ip).mesh_fractions();
      const std::vector<int>& degree = rp.degrees[ip];
      std::vector<double> mesh, raised;
      std::vector<int> degrees;
      raised_from[ip].resize(old.size(), 0.0);
      for (size_t s = 0; s < old.size(); ++s) {
        const double e = errors[ip][s];
        auto [pieces, d] = e > options.tolerance ? ph_refinement(degree[s], e, raised_from[ip][s], options)
                                                 : std::pair<int, int>{1, degree[s]};
        for (int i = 0; i < pieces; ++i) {
          mesh.push_back(old[s] / pieces);
          degrees.push_back(d);
          raised.push_back(pieces == 1 && d > degree[s] ? e : 0.0);
        }
      }
      raised_from[ip] = std::move(raised);
      problem.phase(ip).mesh(mesh);
      problem.phase(ip).segment_degrees(degrees);
    }
    for (int ip = 0; !by_degree && ip < problem.num_phases(); ++ip) {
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
  if (by_degree) result.degrees = result.passes.back().degrees;
  SolveOutcome::Refinement record{options.tolerance, options.max_passes, result.met, {}};
  for (const RefinePass& p : result.passes) record.passes.push_back(p);
  result.outcome.refinement = std::move(record);
  if (!result.met && result.outcome.converged()) {
    const auto& errors = result.passes.back().max_error;
    char text[160];
    std::snprintf(text, sizeof text,
                  "refinement: tolerance %.3g not met after %zu passes (largest segment error %.3g)",
                  options.tolerance, result.passes.size(), *std::max_element(errors.begin(), errors.end()));
    result.outcome.result.status = SolveStatus::refinement_not_met;
    result.outcome.result.message =
        std::string(text).append("; the last pass: ").append(result.outcome.result.message);
  }
  return result;
}

}  // namespace lobatto
