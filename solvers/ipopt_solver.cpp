#include "solvers/ipopt_solver.h"

#include <IpoptConfig.h>
#include <dlfcn.h>

#include <IpIpoptApplication.hpp>
#include <IpIpoptData.hpp>
#include <IpTNLP.hpp>
#include <IpTimingStatistics.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "framework/errors.h"
#include "framework/interrupt.h"
#include "solvers/internal/heap_reuse.h"
#include "solvers/option_text.h"
#include "solvers/solver_registry.h"
#include "solvers/upper_vector_state.h"

namespace lobatto {

std::vector<std::string> closest_names(const std::string& name, const std::vector<std::string>& candidates,
                                       int how_many) {
  auto distance = [](const std::string& a, const std::string& b) {
    std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
    for (size_t i = 1; i <= a.size(); ++i) {
      cur[0] = static_cast<int>(i);
      for (size_t j = 1; j <= b.size(); ++j)
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
      std::swap(prev, cur);
    }
    return prev[b.size()];
  };
  std::vector<std::pair<int, std::string>> d;
  for (const auto& c : candidates) {
    int dist = distance(name, c);
    if (c.find(name) != std::string::npos) dist = std::min(dist, 2);
    d.push_back({dist, c});
  }
  std::sort(d.begin(), d.end());
  std::vector<std::string> r;
  for (int i = 0; i < how_many && i < static_cast<int>(d.size()); ++i) r.push_back(d[i].second);
  return r;
}

namespace {

using Clock = std::chrono::steady_clock;

// By a switch, not an index into a list: a status added or reordered by another Ipopt cannot be
// printed as its neighbour's name.
const char* status_name(Ipopt::SolverReturn status) {
  switch (status) {
    case Ipopt::SUCCESS:
      return "SUCCESS";
    case Ipopt::MAXITER_EXCEEDED:
      return "MAXITER_EXCEEDED";
    case Ipopt::CPUTIME_EXCEEDED:
      return "CPUTIME_EXCEEDED";
    case Ipopt::STOP_AT_TINY_STEP:
      return "STOP_AT_TINY_STEP";
    case Ipopt::STOP_AT_ACCEPTABLE_POINT:
      return "STOP_AT_ACCEPTABLE_POINT";
    case Ipopt::LOCAL_INFEASIBILITY:
      return "LOCAL_INFEASIBILITY";
    case Ipopt::USER_REQUESTED_STOP:
      return "USER_REQUESTED_STOP";
    case Ipopt::FEASIBLE_POINT_FOUND:
      return "FEASIBLE_POINT_FOUND";
    case Ipopt::DIVERGING_ITERATES:
      return "DIVERGING_ITERATES";
    case Ipopt::RESTORATION_FAILURE:
      return "RESTORATION_FAILURE";
    case Ipopt::ERROR_IN_STEP_COMPUTATION:
      return "ERROR_IN_STEP_COMPUTATION";
    case Ipopt::INVALID_NUMBER_DETECTED:
      return "INVALID_NUMBER_DETECTED";
    case Ipopt::TOO_FEW_DEGREES_OF_FREEDOM:
      return "TOO_FEW_DEGREES_OF_FREEDOM";
    case Ipopt::INVALID_OPTION:
      return "INVALID_OPTION";
    case Ipopt::OUT_OF_MEMORY:
      return "OUT_OF_MEMORY";
    case Ipopt::INTERNAL_ERROR:
      return "INTERNAL_ERROR";
    case Ipopt::UNASSIGNED:
      return "UNASSIGNED";
  }
  return "an unknown status";
}

class Adapter : public Ipopt::TNLP {
 public:
  Adapter(Nlp& nlp, const NlpStart& start, const SolverOptions& options, NlpResult& result)
      : nlp_(nlp), start_(start), quiet_(options.quiet), stop_early_(options.stop_early), r_(result) {}

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = nlp_.num_variables();
    m = nlp_.num_constraints();
    nnz_jac = nlp_.jacobian_nonzeros();
    nnz_h = nlp_.hessian_nonzeros();
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, double* xl, double* xu, Ipopt::Index m, double* gl,
                       double* gu) override {
    auto big = [](double v) { return std::isinf(v) ? (v > 0 ? 2e19 : -2e19) : v; };
    for (int i = 0; i < n; ++i) xl[i] = big(nlp_.variable_lower()[i]), xu[i] = big(nlp_.variable_upper()[i]);
    for (int j = 0; j < m; ++j)
      gl[j] = big(nlp_.constraint_lower()[j]), gu[j] = big(nlp_.constraint_upper()[j]);
    return true;
  }
  // Ipopt asks for the multipliers with warm_start_init_point=yes only.
  bool get_starting_point(Ipopt::Index n, bool init_x, double* x, bool init_z, double* z_L, double* z_U,
                          Ipopt::Index m, bool init_lambda, double* lambda) override {
    if (init_x) std::copy(start_.x.begin(), start_.x.begin() + n, x);
    if (init_z) {
      if (start_.bound_lower.size() != static_cast<size_t>(n) ||
          start_.bound_upper.size() != static_cast<size_t>(n))
        return false;
      std::copy(start_.bound_lower.begin(), start_.bound_lower.end(), z_L);
      std::copy(start_.bound_upper.begin(), start_.bound_upper.end(), z_U);
    }
    if (init_lambda) {
      if (start_.lambda.size() != static_cast<size_t>(m)) return false;
      std::copy(start_.lambda.begin(), start_.lambda.end(), lambda);
    }
    return true;
  }
  template <class F>
  bool timed(bool derivative, F&& f) {
    const auto t = Clock::now();
    bool ok = true;
    try {
      f();
    } catch (const std::exception& e) {
      ok = false;  // reported to Ipopt as an evaluation error: it backtracks
    }
    const double dt = std::chrono::duration<double>(Clock::now() - t).count();
    r_.eval_seconds += dt;
    if (derivative) r_.derivative_seconds += dt;
    return ok;
  }
  bool eval_f(Ipopt::Index, const double* x, bool, double& f) override {
    const UpperVectorStateGuard guard;
    return timed(false, [&] { f = nlp_.objective(x); }) && std::isfinite(f);
  }
  bool eval_grad_f(Ipopt::Index n, const double* x, bool, double* g) override {
    const UpperVectorStateGuard guard;
    return timed(true, [&] { nlp_.objective_gradient(x, g); }) && all_finite(g, n);
  }
  bool eval_g(Ipopt::Index, const double* x, bool, Ipopt::Index m, double* g) override {
    const UpperVectorStateGuard guard;
    ++r_.function_evaluations;
    if (stop_early_) last_x_.assign(x, x + nlp_.num_variables());  // the trial point, accepted or not
    return timed(false, [&] { nlp_.constraints(x, g); }) && all_finite(g, m);
  }
  bool eval_jac_g(Ipopt::Index, const double* x, bool, Ipopt::Index, Ipopt::Index nele, Ipopt::Index* rows,
                  Ipopt::Index* cols, double* values) override {
    const UpperVectorStateGuard guard;
    if (!values) {
      for (int k = 0; k < nele; ++k) rows[k] = nlp_.jacobian_rows()[k], cols[k] = nlp_.jacobian_cols()[k];
      return true;
    }
    return timed(true, [&] { nlp_.jacobian(x, values); }) && all_finite(values, nele);
  }
  bool eval_h(Ipopt::Index, const double* x, bool, double sigma, Ipopt::Index, const double* lambda, bool,
              Ipopt::Index nele, Ipopt::Index* rows, Ipopt::Index* cols, double* values) override {
    const UpperVectorStateGuard guard;
    if (!values) {
      for (int k = 0; k < nele; ++k) rows[k] = nlp_.hessian_rows()[k], cols[k] = nlp_.hessian_cols()[k];
      return true;
    }
    return timed(true, [&] { nlp_.hessian(x, sigma, lambda, values); }) && all_finite(values, nele);
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, double obj, double inf_pr,
                             double inf_du, double mu, double, double, double, double alpha_pr, Ipopt::Index,
                             const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    r_.iterations = iter;
    if (!quiet_)
      std::fprintf(stderr, "  iter %4d  objective % .8e  infeasibility %.2e  dual %.2e  mu %.1e  step %.2e\n",
                   static_cast<int>(iter), obj, inf_pr, inf_du, mu, alpha_pr);
    if (stop_early_ && !last_x_.empty()) {
      stopped_early_ = stop_early_(last_x_.data(), inf_du);
      if (!stopped_early_.empty()) return false;
    }
    return !interrupt_requested();  // false: Ipopt stops with USER_REQUESTED_STOP
  }
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const double* x, const double* z_L,
                         const double* z_U, Ipopt::Index m, const double*, const double* lambda, double obj,
                         const Ipopt::IpoptData* data, Ipopt::IpoptCalculatedQuantities*) override {
    if (data != nullptr) {  // TimingStats() is not const in Ipopt 3.11; it is only read here
      Ipopt::TimingStatistics& t = const_cast<Ipopt::IpoptData*>(data)->TimingStats();
      // Ipopt 3.11 does not time MUMPS's numeric factorisation on its own: everything of the
      // linear solves but the back solves (forming, ordering and factorising the KKT matrix).
      r_.backsolve_seconds = t.LinearSystemBackSolve().TotalCpuTime();
      r_.factorization_seconds =
          std::max(0.0, t.StdAugSystemSolverMultiSolve().TotalCpuTime() - r_.backsolve_seconds);
    }
    r_.x.assign(x, x + n);
    r_.bound_lower.assign(z_L, z_L + n);
    r_.bound_upper.assign(z_U, z_U + n);
    r_.lambda.assign(lambda, lambda + m);
    r_.objective = obj;
    switch (status) {
      case Ipopt::SUCCESS:
        r_.status = SolveStatus::optimal;
        break;
      case Ipopt::STOP_AT_ACCEPTABLE_POINT:
        r_.status = SolveStatus::acceptable;
        break;
      case Ipopt::LOCAL_INFEASIBILITY:
        r_.status = SolveStatus::infeasible;
        break;
      case Ipopt::MAXITER_EXCEEDED:
        r_.status = SolveStatus::iteration_limit;
        break;
      case Ipopt::CPUTIME_EXCEEDED:
        r_.status = SolveStatus::time_limit;
        break;
      case Ipopt::USER_REQUESTED_STOP:
        r_.status = stopped_early_.empty() ? SolveStatus::interrupted : SolveStatus::failed;
        break;
      default:
        r_.status = SolveStatus::failed;
    }
    r_.message = stopped_early_.empty() ? std::string("Ipopt: ") + status_name(status)
                                        : "Ipopt: stopped early: " + stopped_early_;
  }

 private:
  static bool all_finite(const double* v, int n) {
    for (int i = 0; i < n; ++i)
      if (!std::isfinite(v[i])) return false;
    return true;
  }
  Nlp& nlp_;
  const NlpStart& start_;
  bool quiet_;
  std::function<std::string(const double*, double)> stop_early_;
  std::vector<double> last_x_;
  std::string stopped_early_;
  NlpResult& r_;
};

// lobatto's own option names; everything else goes to Ipopt.
bool apply_option(Ipopt::IpoptApplication& app, const std::string& key, const std::string& value) {
  auto reg = app.RegOptions()->GetOption(key);
  if (!IsValid(reg)) {
    std::vector<std::string> names;
    for (const auto& [n, _] : app.RegOptions()->RegisteredOptionsList()) names.push_back(n);
    std::string hint;
    for (const auto& c : closest_names(key, names)) hint += (hint.empty() ? "" : ", ") + c;
    throw InputError("unknown Ipopt option '" + key + "'; closest valid names: " + hint);
  }
  std::istringstream in(value);
  switch (reg->Type()) {
    case Ipopt::OT_Number: {
      double v;
      if (!(in >> v) || !in.eof() || !reg->IsValidNumberSetting(v))
        throw InputError("Ipopt option '" + key + "' takes a number in its valid range, got '" + value + "'");
      return app.Options()->SetNumericValue(key, v);
    }
    case Ipopt::OT_Integer: {
      long v;
      if (!(in >> v) || !in.eof() || !reg->IsValidIntegerSetting(static_cast<Ipopt::Index>(v)))
        throw InputError("Ipopt option '" + key + "' takes an integer in its valid range, got '" + value +
                         "'");
      return app.Options()->SetIntegerValue(key, static_cast<Ipopt::Index>(v));
    }
    default: {
      if (!reg->IsValidStringSetting(value)) {
        std::string valid;
        for (const auto& e : reg->GetValidStrings()) valid += (valid.empty() ? "" : ", ") + e.value_;
        throw InputError("Ipopt option '" + key + "' does not take '" + value + "'; valid: " + valid);
      }
      if (key == "linear_solver" && value != "mumps") {
        // Ipopt lists every solver it can call, but the HSL and Pardiso ones are libraries it loads
        // at the first solve: offer them only when they load here.
        const char* library = value == "pardiso" ? "libpardiso.so" : "libhsl.so";
        void* handle = dlopen(library, RTLD_LAZY | RTLD_LOCAL);
        if (!handle)
          throw InputError("Ipopt option 'linear_solver' " + value + " needs " + library +
                           ", which does not load here; valid here: mumps");
        dlclose(handle);
      }
      return app.Options()->SetStringValue(key, value);
    }
  }
}

Ipopt::SmartPtr<Ipopt::IpoptApplication> make_app(const SolverOptions& options, bool warm = false) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->RethrowNonIpoptException(false);
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", 1e-8);
  app->Options()->SetIntegerValue("max_iter", 3000);
  if (warm)
    for (const auto& [k, v] : kWarmStartOptions) apply_option(*app, k, v);
  for (const auto& [k, v] : options.values) {
    if (k == "hessian") {
      if (v != "exact" && v != "limited-memory")
        throw InputError("solver option 'hessian' takes exact or limited-memory, got '" + v + "'");
      app->Options()->SetStringValue("hessian_approximation", v == "exact" ? "exact" : "limited-memory");
      continue;
    }
    apply_option(*app, k, v);
  }
  return app;
}

// Every registered option's value in force, the default where none was set (by lobatto, the
// user or an ipopt.opt file read by Initialize): Ipopt's Get*Value return the default for an
// unset option. An option that cannot be read is left out rather than failing the solve.
std::map<std::string, std::string> options_in_force(Ipopt::IpoptApplication& app) {
  std::map<std::string, std::string> in_force;
  const Ipopt::OptionsList& list = *app.Options();
  for (const auto& [name, option] : app.RegOptions()->RegisteredOptionsList()) {
    try {
      if (option->Type() == Ipopt::OT_Number) {
        Ipopt::Number v = 0;
        list.GetNumericValue(name, v, "");
        in_force[name] = option_text(v);
      } else if (option->Type() == Ipopt::OT_Integer) {
        Ipopt::Index v = 0;
        list.GetIntegerValue(name, v, "");
        in_force[name] = std::to_string(v);
      } else if (option->Type() == Ipopt::OT_String) {
        std::string v;
        list.GetStringValue(name, v, "");
        in_force[name] = v;
      }
    } catch (...) {  // Ipopt's OPTION_INVALID and the like: skip this one
    }
  }
  return in_force;
}

}  // namespace

std::string IpoptSolver::version() const { return IPOPT_VERSION; }

void IpoptSolver::check_options(const SolverOptions& options) const { make_app(options); }

NlpResult IpoptSolver::solve(Nlp& nlp, const std::vector<double>& x0, const SolverOptions& options) {
  return solve_from(nlp, NlpStart{x0, {}, {}, {}}, options, false);
}

NlpResult IpoptSolver::solve_warm(Nlp& nlp, const NlpStart& start, const SolverOptions& options) {
  return solve_from(nlp, start, options, true);
}

NlpResult IpoptSolver::solve_from(Nlp& nlp, const NlpStart& from, const SolverOptions& options, bool warm) {
  const std::vector<double>& x0 = from.x;
  NlpResult result;
  internal::keep_freed_memory_for_reuse();
  auto app = make_app(options, warm);
  const auto start = Clock::now();
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    result.message = "Ipopt failed to initialise";
    return result;
  }
  result.options_in_force = options_in_force(*app);
  InterruptScope interrupt;
  // With exact Hessians Ipopt asks for the Hessian at each iterate right after the Jacobian.
  bool exact = true;
  for (const auto& [k, v] : options.values)
    if (k == "hessian") exact = v == "exact";
  struct HessianHint {
    Nlp& nlp;
    ~HessianHint() { nlp.expect_hessian_with_jacobian(false); }
  } hint{nlp};
  nlp.expect_hessian_with_jacobian(exact);
  Ipopt::SmartPtr<Ipopt::TNLP> tnlp = new Adapter(nlp, from, options, result);
  const auto status = app->OptimizeTNLP(tnlp);
  result.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (result.x.empty()) {
    result.x = x0;
    result.lambda.assign(nlp.num_constraints(), 0.0);
    result.message =
        "Ipopt stopped before an iterate (status " + std::to_string(static_cast<int>(status)) + ")";
  }
  return result;
}

LOBATTO_REGISTER_SOLVER("ipopt", "Ipopt interior point (MUMPS), exact sparse Hessian by default",
                        [] { return std::make_unique<IpoptSolver>(); });

}  // namespace lobatto
