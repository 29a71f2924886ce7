#include "solvers/nlopt_solver.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlopt.hpp>
#include <sstream>

#include "framework/errors.h"
#include "framework/interrupt.h"
#include "solvers/option_text.h"
#include "solvers/solver_registry.h"
#include "solvers/upper_vector_state.h"

namespace lobatto {

namespace {

using Clock = std::chrono::steady_clock;

// "optimal" needs NLopt's success AND this violation of the scaled problem at the returned point.
constexpr double kFeasible = 1e-6;

// The NLopt algorithms this back end accepts, with what they can take.
struct Algorithm {
  const char* name;
  nlopt::algorithm id;
  bool equality;            // takes equality constraints
  bool auglag;              // takes a local optimizer (option 'local')
  bool local_needs_ineq;    // *_AUGLAG_EQ: inequalities go to the local optimizer, so it must take them
  bool finite_bounds;       // global: every variable needs finite bounds
  bool free_local = false;  // LN_AUGLAG*: a derivative-free local optimizer (COBYLA)
};

const std::vector<Algorithm>& algorithms() {
  static const std::vector<Algorithm> a = {
      {"LD_SLSQP", nlopt::LD_SLSQP, true, false, false, false},
      {"AUGLAG", nlopt::AUGLAG, true, true, false, false},
      {"AUGLAG_EQ", nlopt::AUGLAG_EQ, true, true, true, false},
      {"LD_AUGLAG", nlopt::LD_AUGLAG, true, true, false, false},
      {"LD_AUGLAG_EQ", nlopt::LD_AUGLAG_EQ, true, true, true, false},
      {"LN_AUGLAG", nlopt::LN_AUGLAG, true, false, false, false, true},
      {"LN_AUGLAG_EQ", nlopt::LN_AUGLAG_EQ, true, false, false, false, true},
      {"LN_COBYLA", nlopt::LN_COBYLA, true, false, false, false},
      {"GN_ISRES", nlopt::GN_ISRES, true, false, false, true},
      {"LD_MMA", nlopt::LD_MMA, false, false, false, false},      // inequality constraints only
      {"LD_CCSAQ", nlopt::LD_CCSAQ, false, false, false, false},  // inequality constraints only
  };
  return a;
}

std::string algorithm_list(bool with_equalities = false) {
  std::string s = "slsqp, auglag";
  for (const auto& a : algorithms())
    if (a.equality || !with_equalities) s += std::string(", ") + a.name;
  return s;
}

const std::vector<std::string>& option_keys() {
  static const std::vector<std::string> k = {"algorithm", "local",   "constraint_tol", "xtol_rel",
                                             "ftol_rel",  "maxeval", "maxtime"};
  return k;
}

struct Config {
  const Algorithm* algorithm = &algorithms()[0];
  std::string algorithm_label = "LD_SLSQP";
  bool local_mma = false;
  bool local_given = false;
  double constraint_tol = 1e-8, xtol_rel = 1e-10, ftol_rel = 1e-12, maxtime = 0;
  int maxeval = 5000;
};

double number(const std::string& key, const std::string& v, double lo, bool lo_open) {
  std::istringstream in(v);
  double d;
  if (!(in >> d) || !(in >> std::ws).eof() || !std::isfinite(d) || d < lo || (lo_open && d == lo))
    throw InputError("nlopt option '" + key + "' takes a number " + (lo_open ? "> " : ">= ") +
                     (lo == 0 ? std::string("0") : std::to_string(lo)) + ", got '" + v + "'");
  return d;
}

// The entry of algorithms() named v (any case; slsqp for LD_SLSQP), or an InputError.
const Algorithm& find_algorithm(const std::string& v) {
  std::string up = v;
  for (char& ch : up) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  if (up == "SLSQP") up = "LD_SLSQP";
  const Algorithm* found = nullptr;
  for (const auto& a : algorithms())
    if (up == a.name) found = &a;
  if (!found) {
    // A real NLopt name that cannot take constraints gets its own reason.
    const bool is_nlopt = nlopt_algorithm_from_string(up.c_str()) >= 0;
    throw InputError("nlopt option 'algorithm': " +
                     (is_nlopt ? "NLopt's " + up + " cannot take the constraints of an optimal-control NLP"
                               : "unknown algorithm '" + v + "'") +
                     "; valid: " + algorithm_list());
  }
  return *found;
}

int parse_maxeval(const std::string& v) {
  const double d = number("maxeval", v, 1, false);
  if (d != std::floor(d) || d > std::numeric_limits<int>::max())
    throw InputError("nlopt option 'maxeval' takes a positive integer, got '" + v + "'");
  return static_cast<int>(d);
}

// One KEY=VALUE into c, checked on its own (parse checks the combinations).
void set_option(Config& c, const std::string& k, const std::string& v) {
  if (k == "algorithm") {
    const Algorithm& found = find_algorithm(v);
    c.algorithm = &found;
    c.algorithm_label = found.name;
  } else if (k == "local") {
    if (v != "lbfgs" && v != "mma")
      throw InputError("nlopt option 'local' takes lbfgs or mma, got '" + v + "'");
    c.local_mma = v == "mma";
    c.local_given = true;
  } else if (k == "constraint_tol") {
    c.constraint_tol = number(k, v, 0, true);
  } else if (k == "xtol_rel") {
    c.xtol_rel = number(k, v, 0, false);
  } else if (k == "ftol_rel") {
    c.ftol_rel = number(k, v, 0, false);
  } else if (k == "maxtime") {
    c.maxtime = number(k, v, 0, false);
  } else if (k == "maxeval") {
    c.maxeval = parse_maxeval(v);
  } else {
    throw InputError("unknown nlopt option '" + k + "'; valid: " + join_names(option_keys()));
  }
}

Config parse(const SolverOptions& options) {
  Config c;
  for (const auto& [k, v] : options.values) set_option(c, k, v);
  if (c.local_given && !c.algorithm->auglag)
    throw InputError(
        "nlopt option 'local' applies to the AUGLAG algorithms (auglag, AUGLAG, AUGLAG_EQ, LD_AUGLAG, "
        "LD_AUGLAG_EQ), not to " +
        c.algorithm_label);
  if (c.algorithm->local_needs_ineq && !c.local_given) c.local_mma = true;
  return c;
}

// The options of option_keys() this solve runs with, defaults included; 'local' only where the
// algorithm takes a local optimizer of its choosing (the AUGLAG variants with gradients).
std::map<std::string, std::string> options_in_force(const Config& c) {
  std::map<std::string, std::string> in_force = {
      {"algorithm", c.algorithm_label},       {"constraint_tol", option_text(c.constraint_tol)},
      {"xtol_rel", option_text(c.xtol_rel)},  {"ftol_rel", option_text(c.ftol_rel)},
      {"maxeval", std::to_string(c.maxeval)}, {"maxtime", option_text(c.maxtime)}};
  if (c.algorithm->auglag) in_force["local"] = c.local_mma ? "mma" : "lbfgs";
  return in_force;
}

std::string result_name(nlopt::result r) { return nlopt_result_to_string(static_cast<nlopt_result>(r)); }

// The NLP seen through NLopt's dense callbacks. Constraint values and the Jacobian are cached
// at the last point: NLopt asks for the objective, the equality and the inequality block
// separately at the same x.
class Adapter {
 public:
  Adapter(Nlp& nlp, bool quiet, NlpResult& result) : nlp_(nlp), quiet_(quiet), r_(result) {
    n_ = nlp.num_variables();
    const int m = nlp.num_constraints();
    rows_.resize(m);
    for (int k = 0; k < nlp.jacobian_nonzeros(); ++k) rows_[nlp.jacobian_rows()[k]].push_back(k);
    for (int j = 0; j < m; ++j) {
      const double lo = nlp.constraint_lower()[j], hi = nlp.constraint_upper()[j];
      if (lo == hi) {
        eq_.push_back(j);
        continue;
      }
      if (std::isfinite(hi) && hi < 1e19) ineq_.push_back({j, +1.0, hi});   // g - g_u <= 0
      if (std::isfinite(lo) && lo > -1e19) ineq_.push_back({j, -1.0, lo});  // g_l - g <= 0
    }
    g_.resize(m);
    jac_.resize(nlp.jacobian_nonzeros());
  }

  int num_equalities() const { return static_cast<int>(eq_.size()); }
  int num_inequalities() const { return static_cast<int>(ineq_.size()); }

  double objective(const double* x, double* grad) {
    if (stopped_) return HUGE_VAL;
    if (interrupt_requested()) {  // Ctrl-C: stop, keeping the best point seen
      interrupted_ = true;
      if (opt_) opt_->force_stop();
    }
    double f = 0;
    try {
      timed(false, [&] { f = nlp_.objective(x); });
      if (grad) timed(true, [&] { nlp_.objective_gradient(x, grad); });
      if (!std::isfinite(f) || (grad && !all_finite(grad, n_)))
        throw std::runtime_error("non-finite objective");
      ensure(x, false);
    } catch (const std::exception& e) {
      return stop(e.what());
    }
    ++evaluations_;
    const double v = violation(x);
    track(x, f, v);
    if (!quiet_ && evaluations_ % 20 == 0)
      std::fprintf(stderr, "  eval %5d  objective % .8e  max violation %.2e\n", evaluations_, f, v);
    return f;
  }

  // c = g - g_l for the equality rows.
  void equalities(unsigned mc, double* c, const double* x, double* grad) {
    if (!prepare(x, grad != nullptr, c, mc)) return;
    for (unsigned i = 0; i < mc; ++i) {
      const int j = eq_[i];
      c[i] = g_[j] - nlp_.constraint_lower()[j];
      if (grad) fill_row(grad + static_cast<size_t>(i) * n_, j, 1.0);
    }
  }
  // c = s (g - bound) <= 0 for the inequality sides.
  void inequalities(unsigned mc, double* c, const double* x, double* grad) {
    if (!prepare(x, grad != nullptr, c, mc)) return;
    for (unsigned i = 0; i < mc; ++i) {
      const auto& q = ineq_[i];
      c[i] = q.sign * (g_[q.row] - q.bound);
      if (grad) fill_row(grad + static_cast<size_t>(i) * n_, q.row, q.sign);
    }
  }

  bool stopped() const { return stopped_; }
  bool interrupted() const { return interrupted_; }
  const std::string& stop_reason() const { return stop_reason_; }
  int evaluations() const { return evaluations_; }
  bool has_best() const { return !best_x_.empty(); }
  const std::vector<double>& best_x() const { return best_x_; }
  void set_opt(nlopt::opt* o) { opt_ = o; }

 private:
  struct Side {
    int row;
    double sign, bound;
  };

  template <class F>
  void timed(bool derivative, F&& f) {
    const auto t = Clock::now();
    f();
    const double dt = std::chrono::duration<double>(Clock::now() - t).count();
    r_.eval_seconds += dt;
    if (derivative) r_.derivative_seconds += dt;
  }
  static bool all_finite(const double* v, size_t n) {
    for (size_t i = 0; i < n; ++i)
      if (!std::isfinite(v[i])) return false;
    return true;
  }
  // An evaluation failed: NLopt cannot backtrack from it, so stop and keep the best iterate.
  double stop(const std::string& why) {
    if (!stopped_) {
      stopped_ = true;
      stop_reason_ = why;
      if (opt_) opt_->force_stop();
    }
    return HUGE_VAL;
  }
  void ensure(const double* x, bool jacobian) {
    if (!have_g_ || !std::equal(x, x + n_, x_.begin())) {
      x_.assign(x, x + n_);
      have_g_ = have_jac_ = false;
      ++r_.function_evaluations;
      timed(false, [&] { nlp_.constraints(x, g_.data()); });
      if (!all_finite(g_.data(), g_.size())) throw std::runtime_error("non-finite constraint values");
      have_g_ = true;
    }
    if (jacobian && !have_jac_) {
      timed(true, [&] { nlp_.jacobian(x, jac_.data()); });
      if (!all_finite(jac_.data(), jac_.size())) throw std::runtime_error("non-finite Jacobian");
      have_jac_ = true;
    }
  }
  bool prepare(const double* x, bool jacobian, double* c, unsigned mc) {
    try {
      if (stopped_) throw std::runtime_error(stop_reason_);
      ensure(x, jacobian);
      return true;
    } catch (const std::exception& e) {
      stop(e.what());
      for (unsigned i = 0; i < mc; ++i) c[i] = HUGE_VAL;
      return false;
    }
  }
  // NLopt wants the constraint gradients dense (mc x n, row-major): the sparse Jacobian row is
  // scattered into a zeroed row. This dense storage and SLSQP's dense algebra are what limit
  // the problem size of this back end.
  void fill_row(double* row, int j, double sign) {
    std::fill(row, row + n_, 0.0);
    for (int k : rows_[j]) row[nlp_.jacobian_cols()[k]] += sign * jac_[k];
  }
  double violation(const double* x) const {
    double v = 0;
    for (size_t j = 0; j < g_.size(); ++j)
      v = std::max({v, nlp_.constraint_lower()[j] - g_[j], g_[j] - nlp_.constraint_upper()[j]});
    for (int i = 0; i < n_; ++i)
      v = std::max({v, nlp_.variable_lower()[i] - x[i], x[i] - nlp_.variable_upper()[i]});
    return v;
  }
  // The best point seen: the feasible one with the lowest objective, else the least infeasible.
  void track(const double* x, double f, double v) {
    const bool feasible = v <= kFeasible;
    const bool better = best_x_.empty() || (feasible && (!best_feasible_ || f < best_f_)) ||
                        (!feasible && !best_feasible_ && v < best_v_);
    if (!better) return;
    best_x_.assign(x, x + n_);
    best_f_ = f;
    best_v_ = v;
    best_feasible_ = feasible;
  }

  Nlp& nlp_;
  bool quiet_;
  NlpResult& r_;
  nlopt::opt* opt_ = nullptr;
  int n_ = 0;
  std::vector<std::vector<int>> rows_;  // Jacobian entries of each row
  std::vector<int> eq_;
  std::vector<Side> ineq_;
  std::vector<double> x_, g_, jac_;
  bool have_g_ = false, have_jac_ = false;
  int evaluations_ = 0;
  bool stopped_ = false, interrupted_ = false;
  std::string stop_reason_;
  std::vector<double> best_x_;
  double best_f_ = 0, best_v_ = 0;
  bool best_feasible_ = false;
};

double objective_cb(unsigned, const double* x, double* grad, void* data) {
  const UpperVectorStateGuard guard;
  return static_cast<Adapter*>(data)->objective(x, grad);
}
void equality_cb(unsigned m, double* c, unsigned, const double* x, double* grad, void* data) {
  const UpperVectorStateGuard guard;
  static_cast<Adapter*>(data)->equalities(m, c, x, grad);
}
void inequality_cb(unsigned m, double* c, unsigned, const double* x, double* grad, void* data) {
  const UpperVectorStateGuard guard;
  static_cast<Adapter*>(data)->inequalities(m, c, x, grad);
}

// What the algorithm cannot take, refused before NLopt is set up (an InputError naming it).
void check_applicable(const Nlp& nlp, const Config& c, const Adapter& adapter) {
  const int n = nlp.num_variables();
  if (!c.algorithm->equality && adapter.num_equalities() > 0)
    throw InputError(
        "nlopt algorithm " + c.algorithm_label + " takes inequality constraints only, and this NLP has " +
        std::to_string(adapter.num_equalities()) + " equality rows; use one of: " + algorithm_list(true));
  if (c.algorithm->local_needs_ineq && !c.local_mma && adapter.num_inequalities() > 0)
    throw InputError(
        "nlopt option 'local': " + c.algorithm_label +
        " hands the inequality constraints to the local optimizer, which LBFGS cannot take; use local=mma");
  if (c.algorithm->finite_bounds)
    for (int i = 0; i < n; ++i)
      if (!std::isfinite(nlp.variable_lower()[i]) || !std::isfinite(nlp.variable_upper()[i]))
        throw InputError("nlopt algorithm " + c.algorithm_label + " needs finite bounds on every variable; " +
                         nlp.variable_name(i) + " has none");

  // The dense constraint gradients alone (and SLSQP's dense work arrays, of the same order):
  // beyond about 800 MB this back end is the wrong tool.
  const double dense = static_cast<double>(adapter.num_equalities() + adapter.num_inequalities()) * n;
  if (dense > 1e8)
    throw InputError("nlopt needs the constraint gradients dense, " +
                     std::to_string(static_cast<long>(dense * 8e-6)) + " MB for this NLP (" +
                     std::to_string(n) + " variables); use a coarser mesh or the ipopt back end");
}

// Bounds, callbacks and stopping rules of opt; the start x is clamped into the bounds.
void set_up(nlopt::opt& opt, const Nlp& nlp, const Config& c, Adapter& adapter, std::vector<double>& x) {
  const int n = nlp.num_variables();
  std::vector<double> lb(nlp.variable_lower()), ub(nlp.variable_upper());
  for (int i = 0; i < n; ++i) x[i] = std::clamp(x[i], lb[i], ub[i]);  // NLopt refuses a start outside
  opt.set_lower_bounds(lb);
  opt.set_upper_bounds(ub);
  opt.set_min_objective(objective_cb, &adapter);
  if (adapter.num_equalities() > 0)
    opt.add_equality_mconstraint(equality_cb, &adapter,
                                 std::vector<double>(adapter.num_equalities(), c.constraint_tol));
  if (adapter.num_inequalities() > 0)
    opt.add_inequality_mconstraint(inequality_cb, &adapter,
                                   std::vector<double>(adapter.num_inequalities(), c.constraint_tol));
  opt.set_xtol_rel(c.xtol_rel);
  opt.set_ftol_rel(c.ftol_rel);
  opt.set_maxeval(c.maxeval);
  if (c.maxtime > 0) opt.set_maxtime(c.maxtime);
}

// The local optimizer of an AUGLAG variant; returns the label of the whole ("AUGLAG+LD_LBFGS").
// Every AUGLAG variant gets its local optimizer explicitly: NLopt 2.7.1 crashes (a null
// xtol_abs copied in nlopt_set_xtol_abs) when it creates the default one itself.
std::string set_local_optimizer(nlopt::opt& opt, const Config& c, int n) {
  std::string label = c.algorithm_label;
  if (c.algorithm->free_local) {
    nlopt::opt local(nlopt::LN_COBYLA, static_cast<unsigned>(n));
    local.set_xtol_rel(c.xtol_rel);
    local.set_ftol_rel(c.ftol_rel);
    opt.set_local_optimizer(local);
    label += "+LN_COBYLA";
  } else if (c.algorithm->auglag) {
    nlopt::opt local(c.local_mma ? nlopt::LD_MMA : nlopt::LD_LBFGS, static_cast<unsigned>(n));
    local.set_xtol_rel(c.xtol_rel);
    local.set_ftol_rel(c.ftol_rel);
    opt.set_local_optimizer(local);
    label += c.local_mma ? "+LD_MMA" : "+LD_LBFGS";
  }
  return label;
}

// opt.optimize, with NLopt's exceptions turned back into its result codes (what: the message of
// an exception that carries one), so that a failed run still returns its point.
nlopt::result optimize(nlopt::opt& opt, std::vector<double>& x, double& f, std::string& what) {
  nlopt::result status = nlopt::FAILURE;
  try {
    status = opt.optimize(x, f);
  } catch (const nlopt::roundoff_limited&) {
    status = nlopt::ROUNDOFF_LIMITED;
  } catch (const nlopt::forced_stop&) {
    status = nlopt::FORCED_STOP;
  } catch (const std::bad_alloc&) {
    status = nlopt::OUT_OF_MEMORY;
  } catch (const std::invalid_argument& e) {
    status = nlopt::INVALID_ARGS;
    what = e.what();
  } catch (const std::runtime_error& e) {
    status = nlopt::FAILURE;
    what = e.what();
  }
  return status;
}

bool finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double a) { return std::isfinite(a); });
}

// The point returned, into result.x, and its violation. After a normal stop NLopt's x is its
// answer; after an exception it may be anything, so the better of it and the best point seen is
// kept (feasible before infeasible, then the lower objective or the lower violation).
double choose_point(Nlp& nlp, const std::vector<double>& x, const std::vector<double>& x0,
                    nlopt::result status, const Adapter& adapter, NlpResult& result) {
  result.x = x;
  double violation = finite(x) ? max_violation(nlp, x) : INFINITY;
  if (status < 0 && adapter.has_best()) {
    const double vb = max_violation(nlp, adapter.best_x());
    const bool take = !finite(x) || (vb <= kFeasible) > (violation <= kFeasible) ||
                      ((vb <= kFeasible) == (violation <= kFeasible) &&
                       (vb <= kFeasible ? nlp.objective(adapter.best_x().data()) < nlp.objective(x.data())
                                        : vb < violation));
    if (take) result.x = adapter.best_x(), violation = vb;
  }
  if (!finite(result.x)) result.x = x0, violation = max_violation(nlp, x0);
  return violation;
}

// result.message and result.status from NLopt's result code: "optimal" needs NLopt's success
// and a feasible point.
void report(nlopt::result status, const std::string& label, const std::string& what, double violation,
            const Adapter& adapter, NlpResult& result) {
  const bool converged = status == nlopt::SUCCESS || status == nlopt::STOPVAL_REACHED ||
                         status == nlopt::FTOL_REACHED || status == nlopt::XTOL_REACHED;
  char viol[64];
  std::snprintf(viol, sizeof viol, "max violation %.2e", violation);
  result.message = "NLopt " + label + ": " + result_name(status) + " (" + viol + ")";
  if (adapter.stopped())
    result.message += "; evaluation failed: " + adapter.stop_reason();
  else if (!what.empty())
    result.message += ": " + what;
  if (converged && violation <= kFeasible) {
    result.status = SolveStatus::optimal;
  } else if (converged) {
    result.status = SolveStatus::failed;
    result.message += "; stopped on its step or objective tolerance at an infeasible point";
  } else if (status == nlopt::MAXEVAL_REACHED) {
    result.status = SolveStatus::iteration_limit;
  } else if (status == nlopt::MAXTIME_REACHED) {
    result.status = SolveStatus::time_limit;
  } else if (adapter.interrupted()) {
    result.status = SolveStatus::interrupted;
    result.message += "; interrupted";
  } else {
    result.status = SolveStatus::failed;
  }
}

}  // namespace

void NloptSolver::check_options(const SolverOptions& options) const { parse(options); }

std::string NloptSolver::version() const {
  int major = 0, minor = 0, bugfix = 0;
  nlopt_version(&major, &minor, &bugfix);
  char text[48];
  std::snprintf(text, sizeof text, "%d.%d.%d", major, minor, bugfix);
  return text;
}

NlpResult NloptSolver::solve(Nlp& nlp, const std::vector<double>& x0, const SolverOptions& options) {
  const Config c = parse(options);
  NlpResult result;
  result.options_in_force = options_in_force(c);
  const int n = nlp.num_variables();
  Adapter adapter(nlp, options.quiet, result);
  check_applicable(nlp, c, adapter);
  nlopt::opt opt(c.algorithm->id, static_cast<unsigned>(n));
  adapter.set_opt(&opt);
  std::vector<double> x(x0);
  set_up(opt, nlp, c, adapter, x);
  const std::string label = set_local_optimizer(opt, c, n);

  const auto start = Clock::now();
  InterruptScope interrupt;
  double f = HUGE_VAL;
  std::string what;
  const nlopt::result status = optimize(opt, x, f, what);
  result.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  result.iterations = adapter.evaluations();  // NLopt counts no iterations: objective evaluations

  const double violation = choose_point(nlp, x, x0, status, adapter, result);
  result.objective = nlp.objective(result.x.data());
  result.max_violation = violation;
  // NLopt gives no Lagrange multipliers: zeros, so that the driver's conversion still works.
  result.lambda.assign(nlp.num_constraints(), 0.0);
  report(status, label, what, violation, adapter, result);
  return result;
}

LOBATTO_REGISTER_SOLVER("nlopt",
                        "NLopt: SLSQP by default (dense, small meshes), or AUGLAG/COBYLA/...; no multipliers",
                        [] { return std::make_unique<NloptSolver>(); });

}  // namespace lobatto
