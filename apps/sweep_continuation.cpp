#include "apps/sweep_continuation.h"

#include <cstdio>

#include "apps/sweep_record.h"
#include "driver/solution_io.h"

namespace lobatto {

namespace {

int total_iterations(const SolveOutcome::Refinement& r) {
  int n = 0;
  for (const auto& p : r.passes) n += p.iterations;
  return n;
}

constexpr int kBisectionDepth = 2;  // halves, then quarters

std::optional<double> number(const std::string& text) {
  try {
    size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size()) return v;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

struct Start {
  Trajectory guess;
  std::optional<SolutionMultipliers> multipliers;
  GridSettings settings;
};

class Continuation {
 public:
  Continuation(const SweepPlan& plan, const PointSolve& solve, int cap, ContinuationOutcome& c)
      : plan_(plan), solve_(solve), cap_(cap), c_(c) {}

  // The point of `to` from `from`, bisected up to `depth` times while a step is too large.
  std::optional<SolveOutcome> reach(const Start& from, const GridSettings& to, int depth) {
    std::optional<SolveOutcome> o = attempt(from, to);
    if (o || c_.interrupted || depth == 0 || !plan_.refine.warm_start) return o;
    const auto mid = midway(from.settings, to);
    if (!mid) return std::nullopt;
    std::optional<SolveOutcome> half = reach(from, *mid, depth - 1);
    if (!half) return std::nullopt;
    ++intermediate;
    Start next{half->trajectory, std::nullopt, *mid};
    if (plan_.refine.warm_start && !half->solution_multipliers.empty())
      next.multipliers = half->solution_multipliers;
    return reach(next, to, depth - 1);
  }
  int intermediate = 0;
  int solves = 0;

 private:
  std::optional<SolveOutcome> attempt(const Start& from, const GridSettings& to) {
    SolveRequest r = plan_.base;
    for (const auto& kv : to) r.settings.push_back(kv);
    r.solver_options.quiet = true;
    r.guess = from.guess;
    r.start_multipliers = from.multipliers;
    ++solves;
    SolveOutcome o = solve_(r, cap_);
    c_.iterations += o.refinement ? total_iterations(*o.refinement) : o.result.iterations;
    if (o.result.status == SolveStatus::interrupted) c_.interrupted = true;
    if (o.converged()) return o;
    std::string where;
    for (const auto& [k, v] : to) where += (where.empty() ? "" : ",") + k + "=" + v;
    c_.note += (c_.note.empty() ? "" : "; ") + std::string("to ") + where + ": " +
               to_string(o.result.status) +
               (o.result.status == SolveStatus::iteration_limit && cap_ > 0
                    ? " (the cold solve's " + std::to_string(cap_) + " iterations)"
                    : "");
    return std::nullopt;
  }

  const SweepPlan& plan_;
  const PointSolve& solve_;
  int cap_;
  ContinuationOutcome& c_;
};

}  // namespace

int first_pass_iterations(const SolveOutcome& o) {
  if (o.refinement && !o.refinement->passes.empty()) return o.refinement->passes.front().iterations;
  return o.result.iterations;
}

std::optional<GridSettings> midway(const GridSettings& a, const GridSettings& b) {
  if (a.size() != b.size()) return std::nullopt;
  GridSettings mid = b;
  bool differ = false;
  for (size_t k = 0; k < a.size(); ++k) {
    if (a[k].first != b[k].first) return std::nullopt;
    if (a[k].second == b[k].second) continue;
    const auto x = number(a[k].second), y = number(b[k].second);
    if (!x || !y) return std::nullopt;
    char text[32];
    std::snprintf(text, sizeof text, "%.12g", 0.5 * (*x + *y));
    mid[k].second = text;
    differ = true;
  }
  return differ ? std::optional<GridSettings>(mid) : std::nullopt;
}

ContinuationOutcome continue_from(const SweepPlan& plan, size_t i, size_t neighbour,
                                  const PointSolve& solve) {
  ContinuationOutcome c;
  const std::string path = plan.solution_path(neighbour);
  const nlohmann::json solution = read_solution_file(path);
  Start from{trajectory_from_json(solution, "'" + path + "'"), std::nullopt, plan.points[neighbour].settings};
  if (plan.refine.warm_start) {
    SolutionMultipliers m = multipliers_from_json(solution, "'" + path + "'");
    if (!m.empty()) from.multipliers = std::move(m);
  }
  if (const auto record = read_record(plan.record_path(neighbour)))
    c.cold_iterations = record->cold_iterations;
  Continuation run(plan, solve, plan.refine.warm_start ? c.cold_iterations : 0, c);
  c.outcome = run.reach(from, plan.points[i].settings, kBisectionDepth);
  const std::string id = plan.points[neighbour].id;
  c.start = run.solves == 1 ? "neighbour:" + id : "bisection:" + id + ":" + std::to_string(run.intermediate);
  c.solves = run.solves;
  return c;
}

}  // namespace lobatto
