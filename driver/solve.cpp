#include "driver/solve.h"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <tuple>

#include "framework/errors.h"
#include "framework/scaling.h"
#include "solvers/presolve_registry.h"

namespace lobatto {

Problem build_problem(const SolveRequest& request, std::map<std::string, std::string>* effective) {
  const ProblemInfo info = find_problem(request.problem);
  Settings settings(info.settings);
  if (!request.case_name.empty()) {
    const ProblemCase* found = nullptr;
    std::vector<std::string> names;
    for (const auto& c : info.cases) {
      names.push_back(c.name);
      if (c.name == request.case_name) found = &c;
    }
    if (!found)
      throw InputError("problem '" + request.problem + "' has no case '" + request.case_name +
                       "'; cases: " + (names.empty() ? "(none)" : join_names(names)));
    for (const auto& [k, v] : found->settings) settings.set(k, v);
  }
  for (const auto& [k, v] : request.settings) settings.set(k, v);
  settings.check(info.relations);
  Problem problem = info.make(settings);
  for (int i = 0; i < problem.num_phases(); ++i) {
    // A phase that cannot last any time is a mistake of its settings (a final time of 0 or below).
    const Phase& ph = problem.phase(i);
    if (!(ph.tf().upper > ph.t0().lower))
      throw InputError(
          "phase '" + ph.name() + "' cannot have a positive duration: its final time is at most " +
          std::to_string(ph.tf().upper) + " and its initial time at least " + std::to_string(ph.t0().lower));
  }
  const std::string transcription =
      request.transcription.empty() ? info.default_transcription : request.transcription;
  std::vector<int> segments = request.segments;
  const bool defaults = segments.empty();
  if (defaults) {
    auto it = info.default_segments.find(transcription);
    if (it != info.default_segments.end()) segments = it->second;
  }
  if (!segments.empty()) {
    const int n = problem.num_phases();
    if (segments.size() != 1 && static_cast<int>(segments.size()) != n)
      throw InputError("--segments takes one value or one per phase (" + std::to_string(n) + "), got " +
                       std::to_string(segments.size()));
    for (int i = 0; i < n; ++i) {
      int s = segments.size() == 1 ? segments[0] : segments[i];
      if (s < 1) throw InputError("segments must be at least 1, got " + std::to_string(s));
      if (defaults) s = static_cast<int>(std::ceil(s * problem.phase(i).default_mesh_scale() - 1e-9));
      problem.phase(i).segments(s);
    }
  } else {  // no registered default: the phases' own segment counts are the defaults
    for (int i = 0; i < problem.num_phases(); ++i) {
      Phase& ph = problem.phase(i);
      if (ph.default_mesh_scale() != 1.0)
        ph.segments(static_cast<int>(std::ceil(ph.num_segments() * ph.default_mesh_scale() - 1e-9)));
    }
  }
  if (!request.mesh.empty()) {
    if (static_cast<int>(request.mesh.size()) != problem.num_phases())
      throw InputError("the mesh has " + std::to_string(request.mesh.size()) + " phases, the problem " +
                       std::to_string(problem.num_phases()));
    for (int i = 0; i < problem.num_phases(); ++i) problem.phase(i).mesh(request.mesh[i]);
  }
  std::vector<int> degrees = request.degrees;
  if (defaults && degrees.empty() && request.mesh_degrees.empty())
    if (auto it = info.default_degrees.find(transcription); it != info.default_degrees.end())
      degrees = it->second;
  if (!degrees.empty()) {
    const int n = problem.num_phases();
    if (degrees.size() != 1 && static_cast<int>(degrees.size()) != n)
      throw InputError("--segments with degrees takes one value or one per phase (" + std::to_string(n) +
                       "), got " + std::to_string(degrees.size()));
    for (int i = 0; i < n; ++i)
      if (const int d = degrees.size() == 1 ? degrees[0] : degrees[i]; d > 0)
        problem.phase(i).segment_degrees({d});
  }
  // Degrees are radau's: asked for with another transcription they are refused; a problem's own
  // or a mesh file's are left out, so that the problem solves with any transcription.
  if (make_transcription(transcription)->default_degree() == 0) {
    if (std::any_of(degrees.begin(), degrees.end(), [](int d) { return d > 0; }))
      throw InputError(
          "--segments N:D gives segment degrees, which only a transcription of a degree per segment "
          "takes (radau): " +
          transcription + " has a fixed degree");
    for (int i = 0; i < problem.num_phases(); ++i) problem.phase(i).segment_degrees({});
    if (effective) *effective = settings.all();
    return problem;
  }
  if (!request.mesh_degrees.empty()) {
    if (static_cast<int>(request.mesh_degrees.size()) != problem.num_phases())
      throw InputError("the mesh's degrees have " + std::to_string(request.mesh_degrees.size()) +
                       " phases, the problem " + std::to_string(problem.num_phases()));
    for (int i = 0; i < problem.num_phases(); ++i)
      if (!request.mesh_degrees[i].empty()) problem.phase(i).segment_degrees(request.mesh_degrees[i]);
  }
  if (effective) *effective = settings.all();
  return problem;
}

namespace {
void check_presolve(const std::string& presolve) {
  if (!presolve.empty()) find_presolve(presolve);  // InputError naming the registered ones
}
}  // namespace

NlpSizeEstimate estimate_nlp_size(const Problem& problem, const std::string& transcription,
                                  const std::string& solver) {
  auto size_with = [&](int grown_phase) {
    Problem p = problem;
    for (int i = 0; i < p.num_phases(); ++i) {
      // Every segment at the phase's highest degree (radau): an estimate that errs on the large side.
      const std::vector<int> degrees = p.phase(i).segment_degrees();
      p.phase(i).segments(i == grown_phase ? 2 : 1);
      if (!degrees.empty()) p.phase(i).segment_degrees({*std::max_element(degrees.begin(), degrees.end())});
    }
    const auto nlp = make_transcription(transcription)->transcribe(p);
    return NlpSizeEstimate{double(nlp->num_variables()), double(nlp->jacobian_nonzeros()),
                           double(nlp->hessian_nonzeros())};
  };
  const NlpSizeEstimate base = size_with(-1);
  NlpSizeEstimate e = base;
  for (int i = 0; i < problem.num_phases(); ++i) {
    const NlpSizeEstimate grown = size_with(i);
    const double more = problem.phase(i).num_segments() - 1.0;
    e.variables += more * (grown.variables - base.variables);
    e.jacobian_nonzeros += more * (grown.jacobian_nonzeros - base.jacobian_nonzeros);
    e.hessian_nonzeros += more * (grown.hessian_nonzeros - base.hessian_nonzeros);
  }
  // Per non-zero: the NLP's own arrays, the scaled copies and Ipopt's KKT matrix with MUMPS' fill
  // (the lunar case A: 124k non-zeros, 30 MB above the process's start); NLopt's algorithms keep
  // dense n x n matrices.
  e.bytes = 400.0 * (e.jacobian_nonzeros + e.hessian_nonzeros) + 1000.0 * e.variables;
  if (solver == "nlopt") e.bytes += 24.0 * e.variables * e.variables;
  return e;
}

double available_memory() {
  double bytes = std::numeric_limits<double>::infinity();
  std::ifstream meminfo("/proc/meminfo");
  for (std::string key; meminfo >> key;) {
    double kb = 0;
    meminfo >> kb;
    if (key == "MemAvailable:") bytes = kb * 1024.0;
    meminfo.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
    bytes = std::min(bytes, static_cast<double>(limit.rlim_cur));
  return bytes;
}

void validate(const SolveRequest& request) {
  check_presolve(request.presolve);
  if (request.threads < 0)
    throw InputError("threads must be 0 (one per hardware thread) or a positive count, got " +
                     std::to_string(request.threads));
  const ProblemInfo info = find_problem(request.problem);
  const Problem problem = build_problem(request);
  if (request.guess) {  // a guess of other phases is refused now, not when it is read into the NLP
    const auto& g = request.guess->phases;
    bool common = false;
    std::string have, want;
    for (size_t k = 0; k < g.size(); ++k) {
      have += (have.empty() ? "'" : ", '") + g[k].name + "'";
      for (int i = 0; i < problem.num_phases(); ++i)
        common =
            common || g[k].name == problem.phase(i).name() || (g[k].name.empty() && static_cast<int>(k) == i);
    }
    for (int i = 0; i < problem.num_phases(); ++i)
      want += (want.empty() ? "'" : ", '") + problem.phase(i).name() + "'";
    if (!common)
      throw InputError("the guess has phases " + (have.empty() ? std::string("none") : have) +
                       ", the problem " + want + ": none in common (a guess's phases are matched by name)");
  }
  const std::string transcription =
      request.transcription.empty() ? info.default_transcription : request.transcription;
  make_transcription(transcription);
  make_solver(request.solver)->check_options(request.solver_options);
  // Too large for the machine: refused now, with the estimate, instead of growing until it is killed.
  const NlpSizeEstimate size = estimate_nlp_size(problem, transcription, request.solver);
  const double limit = request.max_memory > 0 ? request.max_memory : available_memory();
  if (size.bytes > limit) {
    char text[400];
    std::snprintf(
        text, sizeof text,
        "this mesh's NLP would take about %.3g GB (%.3g variables, %.3g Jacobian and %.3g Hessian "
        "non-zeros), more than the %.3g GB %s; use fewer segments, or --max-memory BYTES to allow it",
        size.bytes / 1e9, size.variables, size.jacobian_nonzeros, size.hessian_nonzeros, limit / 1e9,
        request.max_memory > 0 ? "that --max-memory allows" : "available now");
    throw InputError(text);
  }
}

SolveOutcome solve(const SolveRequest& request) {
  const ProblemInfo info = find_problem(request.problem);
  std::map<std::string, std::string> settings;
  Problem problem = build_problem(request, &settings);
  SolveRequest r = request;
  if (r.transcription.empty()) r.transcription = info.default_transcription;
  // The problem's own options for this back end first, so that the request's override them.
  if (auto it = info.solver_options.find(r.solver); it != info.solver_options.end())
    r.solver_options.values.insert(r.solver_options.values.begin(), it->second.begin(), it->second.end());
  SolveOutcome out = solve(std::move(problem), r);
  out.settings = settings;
  return out;
}

namespace {

PhaseTrajectory* find_phase(Trajectory& t, const std::string& name) {
  for (auto& p : t.phases)
    if (p.name == name) return &p;
  return nullptr;
}

// The NLP sees a periodic control only at its points, where u and u + period are the same: a
// solution may jump by whole periods between neighbouring points (more so in a widened window),
// which the continuous control between them, interpolated for re-integration and refinement,
// would follow through every other direction. Unwrapping takes each point's value nearest its
// predecessor's: the same NLP solution, and the control it means.
void unwrap_periodic_controls(const Problem& problem, Trajectory& t) {
  for (int ip = 0; ip < problem.num_phases(); ++ip) {
    const Phase& phase = problem.phase(ip);
    PhaseTrajectory* pt = find_phase(t, phase.name());
    if (!pt) continue;
    const auto& specs = phase.control_specs();
    for (size_t c = 0; c < specs.size(); ++c) {
      const double period = specs[c].period;
      if (!(period > 0)) continue;
      for (size_t k = 1; k < pt->controls.size(); ++k) {
        double& u = pt->controls[k][c];
        u += period * std::round((pt->controls[k - 1][c] - u) / period);
      }
    }
  }
}

// Unwraps every periodic control of `t` and widens its bounds in `problem` by a period on each
// side when the unwrapped values leave them, or, with `on_bound`, when any value sits on one.
// Returns what was widened ("" when nothing was).
std::string widen_periodic_bounds(Problem& problem, Trajectory& t, bool on_bound) {
  unwrap_periodic_controls(problem, t);
  std::string what;
  for (int ip = 0; ip < problem.num_phases(); ++ip) {
    Phase& phase = problem.phase(ip);
    PhaseTrajectory* pt = find_phase(t, phase.name());
    if (!pt) continue;
    std::vector<VariableSpec> specs = phase.control_specs();
    bool changed = false;
    for (size_t c = 0; c < specs.size(); ++c) {
      VariableSpec& v = specs[c];
      if (!(v.period > 0) || !std::isfinite(v.lower) || !std::isfinite(v.upper)) continue;
      const double tol = 1e-6 * v.period;
      bool outside = false, touching = false;
      // (A Radau phase's start control is the first segment's polynomial there, not held to the bounds.)
      const size_t first = !pt->segments.empty() && pt->segments.front().radau ? 1 : 0;
      for (size_t k = first; k < pt->controls.size(); ++k) {
        const double u = pt->controls[k][c];
        outside = outside || u < v.lower - tol || u > v.upper + tol;
        touching = touching || u <= v.lower + tol || u >= v.upper - tol;
      }
      if (outside || (on_bound && touching)) {
        v.lower -= v.period;
        v.upper += v.period;
        changed = true;
        char buf[256];
        std::snprintf(buf, sizeof buf, "%s%s of %s to [%.6g, %.6g]", what.empty() ? "" : "; ", v.name.c_str(),
                      phase.name().c_str(), v.lower, v.upper);
        what += buf;
      }
    }
    if (changed) phase.controls(specs);
  }
  return what;
}

// With every phase time-periodic, shifts `t` by one period (each phase's own) away from a time
// window bound that a phase's initial or final time sits on, when the shifted times fit all the
// windows. Returns what was shifted ("" when nothing was).
std::string shift_periodic_times(const Problem& problem, Trajectory& t) {
  if (problem.num_phases() == 0) return "";
  std::vector<PhaseTrajectory*> pts;
  for (int ip = 0; ip < problem.num_phases(); ++ip) {
    const Phase& phase = problem.phase(ip);
    if (!(phase.time_period() > 0)) return "";
    PhaseTrajectory* pt = find_phase(t, phase.name());
    if (!pt || pt->time.empty()) return "";
    pts.push_back(pt);
  }
  int direction = 0;
  std::string where;
  for (int ip = 0; ip < problem.num_phases(); ++ip) {
    const Phase& phase = problem.phase(ip);
    // Generous: a shift is always harmless (the same problem), and a solve stalled against the
    // window's edge ends near it, not on it (a minute from it, for a 27-day period).
    const double tol = 1e-3 * phase.time_period();
    for (auto [spec, value, end] : {std::tuple{phase.t0(), pts[ip]->time.front(), "initial"},
                                    std::tuple{phase.tf(), pts[ip]->time.back(), "final"}}) {
      if (!(spec.lower < spec.upper)) continue;  // a fixed time is no window
      int d = 0;
      if (value <= spec.lower + tol) d = +1;
      if (value >= spec.upper - tol) d = -1;
      if (d == 0) continue;
      if (direction != 0 && d != direction) return "";  // squeezed from both sides
      direction = d;
      if (where.empty()) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "the %s time of %s on its %s bound %.6g", end, phase.name().c_str(),
                      d > 0 ? "lower" : "upper", d > 0 ? spec.lower : spec.upper);
        where = buf;
      }
    }
  }
  if (direction == 0) return "";
  for (int ip = 0; ip < problem.num_phases(); ++ip) {
    const Phase& phase = problem.phase(ip);
    const double shift = direction * phase.time_period();
    const double t0 = pts[ip]->time.front() + shift, tf = pts[ip]->time.back() + shift;
    if (t0 < phase.t0().lower || t0 > phase.t0().upper || tf < phase.tf().lower || tf > phase.tf().upper)
      return "";
  }
  for (int ip = 0; ip < problem.num_phases(); ++ip)
    for (double& v : pts[ip]->time) v += direction * problem.phase(ip).time_period();
  return where + (direction > 0 ? ": shifted a period later" : ": shifted a period earlier");
}

SolveOutcome solve_once(Problem problem, const SolveRequest& request);

}  // namespace

SolveOutcome solve(Problem problem, const SolveRequest& request) {
  SolveRequest req = request;
  std::string widened;
  if (req.guess) widened = widen_periodic_bounds(problem, *req.guess, false);  // e.g. a widened neighbour
  SolveOutcome out = solve_once(std::move(problem), req);
  int iterations = out.result.iterations;
  std::string shifted, kept;
  for (int round = 0; round < 3 && out.result.status != SolveStatus::interrupted; ++round) {
    Problem next = out.problem;
    Trajectory start = out.trajectory;
    const std::string what = widen_periodic_bounds(next, start, true);
    std::string moved = shift_periodic_times(next, start);
    if (!moved.empty() && out.stalled_on_window_edge)
      moved += " (stalled there, stopped at iteration " + std::to_string(out.result.iterations) + ")";
    if (what.empty() && moved.empty()) break;
    if (!request.solver_options.quiet) {
      if (!what.empty())
        std::fprintf(stderr, "lobatto: a periodic control ended on a bound; widened %s and re-solving\n",
                     what.c_str());
      if (!moved.empty()) std::fprintf(stderr, "lobatto: periodic time: %s; re-solving\n", moved.c_str());
    }
    req.guess = start;
    if (req.start_multipliers) req.start_multipliers = out.solution_multipliers;
    SolveOutcome again = solve_once(std::move(next), req);
    iterations += again.result.iterations;
    if (out.converged() && !again.converged()) {
      // A converged solution (its control on a bound of its window, or its times a period off)
      // is a result; a re-solve that fails from it does not replace it.
      kept = " (a re-solve with " +
             (what.empty() ? moved : "widened " + what + (moved.empty() ? "" : "; " + moved)) + " ended " +
             to_string(again.result.status) + "; kept the converged solution before it)";
      break;
    }
    if (!what.empty()) widened += (widened.empty() ? "" : "; ") + what;
    if (!moved.empty()) shifted += (shifted.empty() ? "" : "; ") + moved;
    out = std::move(again);
  }
  if (!widened.empty()) out.result.message += " (periodic control bounds widened: " + widened + ")";
  if (!shifted.empty()) out.result.message += " (periodic time: " + shifted + ")";
  out.result.message += kept;
  if (!widened.empty() || !shifted.empty() || !kept.empty()) out.result.iterations = iterations;
  out.request = request;
  return out;
}

namespace {

// The multipliers of a solution for the rows and variables of nlp.
CarriedMultipliers carry_to(const TranscribedNlp& nlp, const SolutionMultipliers& from) {
  std::vector<std::string> row_names, variable_names;
  std::vector<MultiplierPlace> row_places, variable_places;
  for (int j = 0; j < nlp.num_constraints(); ++j)
    row_names.push_back(nlp.constraint_name(j)), row_places.push_back(nlp.constraint_place(j));
  for (int i = 0; i < nlp.num_variables(); ++i)
    variable_names.push_back(nlp.variable_name(i)), variable_places.push_back(nlp.variable_place(i));
  return carry_multipliers(from, row_names, row_places, variable_names, variable_places);
}

// Every multiplier of a result with its place; none from a back end without them (NLopt's zeros).
SolutionMultipliers record_multipliers(const TranscribedNlp& nlp, const NlpResult& r) {
  SolutionMultipliers m;
  if (static_cast<int>(r.lambda.size()) != nlp.num_constraints() ||
      std::all_of(r.lambda.begin(), r.lambda.end(), [](double l) { return l == 0.0; }))
    return m;
  for (int j = 0; j < nlp.num_constraints(); ++j)
    m.constraints.push_back({nlp.constraint_name(j), r.lambda[j], nlp.constraint_place(j), nlp.is_defect(j)});
  if (static_cast<int>(r.bound_lower.size()) == nlp.num_variables() &&
      r.bound_upper.size() == r.bound_lower.size())
    for (int i = 0; i < nlp.num_variables(); ++i)
      if (std::isfinite(nlp.variable_lower()[i]) || std::isfinite(nlp.variable_upper()[i]))
        m.bounds.push_back({nlp.variable_name(i), r.bound_lower[i], r.bound_upper[i], nlp.variable_place(i)});
  return m;
}

// A solve pushing a time-periodic phase's time into its window's edge stalls there: the bound's
// multiplier grows without limit (dual infeasibility 1e15 and beyond, seconds an iteration) until
// an iteration or time limit stops it, and solve() then shifts the times a period and re-solves.
// This watch stops it as soon as it is stalled there, with the same test for the edge as the
// shift (within a thousandth of the period) and the dual infeasibility at or above 1e12 for 5
// iterations in a row (lunar case D on Radau reaches 2e10 there and recovers, to the better
// optimum). Empty when some phase is not time-periodic.
std::function<std::string(const double*, double)> periodic_edge_watch(const Problem& problem,
                                                                      const TranscribedNlp& nlp,
                                                                      const Scaling& scaling) {
  struct Edge {
    int variable;
    double lower, upper, tol;
  };
  std::vector<Edge> edges;
  for (int ip = 0; ip < problem.num_phases(); ++ip)
    if (!(problem.phase(ip).time_period() > 0)) return {};
  for (int i = 0; i < nlp.num_variables(); ++i) {
    const double lo = nlp.variable_lower()[i], hi = nlp.variable_upper()[i];
    if (!(lo < hi)) continue;
    const std::string name = nlp.variable_name(i);
    for (int ip = 0; ip < problem.num_phases(); ++ip) {
      const Phase& phase = problem.phase(ip);
      if (name == phase.name() + ": initial time" || name == phase.name() + ": final time")
        edges.push_back({i, lo, hi, 1e-3 * phase.time_period()});
    }
  }
  if (edges.empty()) return {};
  constexpr int kStalledIterations = 5;
  constexpr double kStalledDual = 1e12;
  return [edges, scale = scaling.x, in_a_row = 0](const double* y, double dual) mutable -> std::string {
    std::string on_edge;
    for (const Edge& e : edges) {
      const double t = scale[e.variable] * y[e.variable];
      if (t <= e.lower + e.tol || t >= e.upper - e.tol) on_edge = "a phase time on its window's edge";
    }
    in_a_row = (!on_edge.empty() && dual >= kStalledDual) ? in_a_row + 1 : 0;
    if (in_a_row < kStalledIterations) return "";
    return on_edge + " with the dual infeasibility above 1e12 for " + std::to_string(kStalledIterations) +
           " iterations in a row (stalled there)";
  };
}

// The back end from y0 (scaled), warm-started from the request's multipliers when it has them
// and the back end takes them; `warm_start` says how they were carried.
NlpResult run_back_end(Solver& solver, const TranscribedNlp& nlp, ScaledNlp& scaled,
                       const std::vector<double>& y0, const SolveRequest& request, std::string& warm_start) {
  if (!request.start_multipliers || request.start_multipliers->empty() || !solver.takes_multipliers())
    return solver.solve(scaled, y0, request.solver_options);
  const CarriedMultipliers carried = carry_to(nlp, *request.start_multipliers);
  warm_start = carried.same_nlp
                   ? "the same NLP"
                   : "by place " + std::to_string(carried.by_place) + ", by name " +
                         std::to_string(carried.by_name) + ", not carried " + std::to_string(carried.missing);
  const NlpStart start{y0, scaled.multipliers_to_scaled(carried.lambda),
                       scaled.bound_multipliers_to_scaled(carried.bound_lower),
                       scaled.bound_multipliers_to_scaled(carried.bound_upper)};
  return solver.solve_warm(scaled, start, request.solver_options);
}

SolveOutcome solve_once(Problem problem, const SolveRequest& request) {
  SolveOutcome out;
  out.request = request;
  out.problem = std::move(problem);
  out.transcription = request.transcription.empty() ? "hermite-simpson" : request.transcription;
  auto transcription = make_transcription(out.transcription);
  auto solver = make_solver(request.solver);
  solver->check_options(request.solver_options);
  check_presolve(request.presolve);

  auto nlp = transcription->transcribe(out.problem);
  nlp->threads = request.threads;
  if (request.guess) nlp->set_initial_point(*request.guess);
  out.variables = nlp->num_variables();
  out.constraints = nlp->num_constraints();
  out.jacobian_nonzeros = nlp->jacobian_nonzeros();
  out.hessian_nonzeros = nlp->hessian_nonzeros();
  out.segments = nlp->segments();

  const std::vector<double> x0 = nlp->initial_point();
  require_finite(*nlp, x0, "the initial guess");
  const Scaling scaling =
      request.scaling ? automatic_scaling(*nlp, x0, nlp->variable_scale_hint, nlp->constraint_scale_hint)
                      : identity_scaling(*nlp);
  ScaledNlp scaled(*nlp, scaling);
  std::vector<double> y0 = scaled.to_scaled(x0);
  if (!request.presolve.empty())
    y0 = find_presolve(request.presolve)(scaled, y0, request.solver_options.quiet,
                                         &out.presolve_violation_before, &out.presolve_violation_after);
  SolveRequest watched = request;
  auto stalled = std::make_shared<bool>(false);
  if (!watched.solver_options.stop_early)
    if (auto watch = periodic_edge_watch(out.problem, *nlp, scaling))
      watched.solver_options.stop_early = [watch, stalled](const double* y, double dual) mutable {
        std::string why = watch(y, dual);
        *stalled = *stalled || !why.empty();
        return why;
      };
  out.result = run_back_end(*solver, *nlp, scaled, y0, watched, out.warm_start);
  out.stalled_on_window_edge = *stalled && out.result.status != SolveStatus::optimal;
  out.result.x = scaled.from_scaled(out.result.x);
  out.result.lambda = scaled.multipliers_from_scaled(out.result.lambda);
  out.result.bound_lower = scaled.bound_multipliers_from_scaled(out.result.bound_lower);
  out.result.bound_upper = scaled.bound_multipliers_from_scaled(out.result.bound_upper);
  out.result.max_violation = max_violation(*nlp, out.result.x);
  out.objective = out.problem.objective_sign() * nlp->objective(out.result.x.data());
  out.result.objective = out.objective;
  out.worst = largest_violations(*nlp, out.result.x, 5);
  if (out.result.status != SolveStatus::optimal) {
    out.non_finite = non_finite_values(*nlp, out.result.x, 5);
    if (out.non_finite.empty()) out.non_finite = non_finite_values(*nlp, x0, 5);
  }
  out.trajectory = nlp->trajectory(out.result.x.data());
  // (A back end without multipliers, NLopt's, returns zeros: no costates from those.)
  if (static_cast<int>(out.result.lambda.size()) == nlp->num_constraints() &&
      std::any_of(out.result.lambda.begin(), out.result.lambda.end(), [](double l) { return l != 0.0; }))
    nlp->add_costates(out.result.x.data(), out.result.lambda.data(), out.trajectory);
  if (static_cast<int>(out.result.lambda.size()) == nlp->num_constraints())
    for (int j = 0; j < nlp->num_constraints(); ++j)
      if (!nlp->is_defect(j)) out.multipliers.push_back({nlp->constraint_name(j), out.result.lambda[j]});
  out.solution_multipliers = record_multipliers(*nlp, out.result);
  if (static_cast<int>(out.result.bound_lower.size()) == nlp->num_variables() &&
      out.result.bound_upper.size() == out.result.bound_lower.size())
    for (int i = 0; i < nlp->num_variables(); ++i)
      if (std::isfinite(nlp->variable_lower()[i]) || std::isfinite(nlp->variable_upper()[i]))
        out.bound_multipliers.push_back(
            {nlp->variable_name(i), out.result.bound_lower[i], out.result.bound_upper[i]});
  unwrap_periodic_controls(out.problem, out.trajectory);
  // The simulation is recorded at up to 10 samples a segment (a line to draw, not a table).
  std::vector<std::vector<double>> simulation_times;
  for (int ip = 0; ip < out.problem.num_phases(); ++ip) {
    const PhaseTrajectory& p = out.trajectory.phases[ip];
    const int n = request.dense > 0 ? request.dense : out.problem.phase(ip).dense_output();
    out.dense.push_back(dense_samples(p, n));
    simulation_times.push_back(n <= 10 ? out.dense.back().time : dense_samples(p, 10).time);
  }
  if (request.verify) {
    out.verification = verify(out.problem, out.trajectory, {}, simulation_times);
    out.link_verification = verify_links(out.problem, out.trajectory, out.verification);
  }
  if (out.problem.summary()) out.summary = out.problem.summary()(out.trajectory);
  return out;
}

}  // namespace

}  // namespace lobatto
