#include "driver/refine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "framework/errors.h"
#include "transcriptions/collocation_scheme.h"

namespace lobatto {

namespace {

constexpr double kRefineMargin = 0.1;   // a split aims at this fraction of the tolerance
constexpr double kNearTolerance = 0.5;  // a segment above this fraction of it is split with the others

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

// The h rule for one segment of error e (local error ~ h^(order+1)): above the tolerance, enough
// pieces that the predicted error is a tenth of it, at least 2 and at most max_split; within a
// factor 2 below it, 2 pieces (a re-solve moves such a neighbour above the tolerance, and
// refining one segment a pass stalls); otherwise 1.
int h_pieces(double e, int order, const RefineOptions& o) {
  if (!std::isfinite(e)) return o.max_split;  // the re-integration diverged: split as much as allowed
  if (e > o.tolerance) {
    const double pieces = std::ceil(std::pow(e / (kRefineMargin * o.tolerance), 1.0 / (order + 1)));
    return static_cast<int>(std::clamp(pieces, 2.0, static_cast<double>(std::max(o.max_split, 2))));
  }
  return e > kNearTolerance * o.tolerance ? 2 : 1;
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
    SolveRequest this_pass = r;
    if (pass == 0 && options.first_pass_max_iter > 0)
      this_pass.solver_options.values.push_back({"max_iter", std::to_string(options.first_pass_max_iter)});
    const auto started = std::chrono::steady_clock::now();
    result.outcome = solve(problem, this_pass);
    result.outcome.settings = settings;
    RefinePass rp;
    rp.pass = pass;
    rp.objective = result.outcome.objective;
    // The whole pass: with periodic re-solves the outcome's own wall time is the last solve's.
    rp.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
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
    // The objective criterion (options.objective_tolerance): a second pass at least, and a change
    // from the pass before within it.
    bool objective_met = true;
    if (options.objective_tolerance > 0) {
      const double before = result.passes.empty() ? NAN : result.passes.back().objective;
      objective_met =
          std::abs(rp.objective - before) <= options.objective_tolerance * (1 + std::abs(rp.objective));
    }
    const bool errors_met = met;
    met = met && objective_met;
    result.passes.push_back(rp);
    if (progress) progress(rp);
    result.met = met && result.outcome.converged();
    if (met || !result.outcome.converged() || pass >= options.max_passes) break;
    // ph: each segment above the tolerance by ph_refinement; h: by h_pieces. With the segments
    // within the tolerance and the objective not yet settled, the segments above a tenth of it
    // (all, if none is) get one degree more (or, at the most, 2 pieces) or 2 pieces.
    auto objective_only = [&](int ip, size_t s) {
      const double largest = *std::max_element(errors[ip].begin(), errors[ip].end());
      return errors_met && (errors[ip][s] > kRefineMargin * options.tolerance ||
                            largest <= kRefineMargin * options.tolerance);
    };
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
        if (objective_only(ip, s))
          std::tie(pieces, d) = degree[s] < options.max_degree ? std::pair<int, int>{1, degree[s] + 1}
                                                               : std::pair<int, int>{2, degree[s]};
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
        const int k = objective_only(ip, s) ? 2 : h_pieces(errors[ip][s], order, options);
        for (int i = 0; i < k; ++i) mesh.push_back(old[s] / k);
      }
      problem.phase(ip).mesh(mesh);
    }
    r.guess = result.outcome.trajectory;
    // The next pass starts from this one's multipliers too, interpolated onto the new mesh.
    if (options.warm_start) r.start_multipliers = result.outcome.solution_multipliers;
  }
  for (int ip = 0; ip < problem.num_phases(); ++ip) result.mesh.push_back(problem.phase(ip).mesh_fractions());
  if (by_degree) result.degrees = result.passes.back().degrees;
  SolveOutcome::Refinement record{options.tolerance, options.max_passes, result.met, {}};
  for (const RefinePass& p : result.passes) record.passes.push_back(p);
  result.outcome.refinement = std::move(record);
  if (!result.met && result.outcome.converged()) {
    const auto& errors = result.passes.back().max_error;
    const double largest = *std::max_element(errors.begin(), errors.end());
    char text[200];
    if (largest <= options.tolerance && result.passes.size() > 1) {  // the objective criterion, then
      const double j = result.passes.back().objective,
                   before = result.passes[result.passes.size() - 2].objective;
      std::snprintf(
          text, sizeof text,
          "refinement: the objective still changed by %.3g (relative to 1 + |J|) in the last of %zu "
          "passes, above %.3g (every segment within %.3g)",
          std::abs(j - before) / (1 + std::abs(j)), result.passes.size(), options.objective_tolerance,
          options.tolerance);
    } else {
      std::snprintf(text, sizeof text,
                    "refinement: tolerance %.3g not met after %zu passes (largest segment error %.3g)",
                    options.tolerance, result.passes.size(), largest);
    }
    result.outcome.result.status = SolveStatus::refinement_not_met;
    result.outcome.result.message =
        std::string(text).append("; the last pass: ").append(result.outcome.result.message);
  }
  return result;
}

}  // namespace lobatto
