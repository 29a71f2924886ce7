#include "solvers/ceres_feasibility.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "framework/interrupt.h"
#include "solvers/presolve_registry.h"
#include "solvers/upper_vector_state.h"

namespace lobatto {

namespace {

using Clock = std::chrono::steady_clock;

bool has_bound(double b) { return std::isfinite(b) && std::abs(b) < 1e19; }

// Ctrl-C ends a Ceres run at its next iteration, keeping that iterate.
class StopOnInterrupt : public ceres::IterationCallback {
 public:
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    const UpperVectorStateGuard guard;
    return interrupt_requested() ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }
};

}  // namespace

struct CeresLeastSquares::Impl : public ceres::EvaluationCallback {
  using Objective = CeresLeastSquares::Objective;

  Impl(CeresLeastSquares& owner, Nlp& nlp, const std::vector<double>& x0, Objective objective)
      : owner(owner), nlp(nlp), n(nlp.num_variables()), m(nlp.num_constraints()), kind(objective) {
    // Unique columns of each row; duplicate triplets add up.
    row_cols.resize(m);
    entry_pos.resize(nlp.jacobian_nonzeros());
    for (int k = 0; k < nlp.jacobian_nonzeros(); ++k) {
      auto& cols = row_cols[nlp.jacobian_rows()[k]];
      auto it = std::find(cols.begin(), cols.end(), nlp.jacobian_cols()[k]);
      if (it == cols.end()) it = cols.insert(cols.end(), nlp.jacobian_cols()[k]);
      entry_pos[k] = {nlp.jacobian_rows()[k], static_cast<int>(it - cols.begin())};
    }
    row_vals.resize(m);
    for (int j = 0; j < m; ++j) row_vals[j].assign(row_cols[j].size(), 0.0);

    z.resize(n);
    for (int i = 0; i < n; ++i) z[i] = std::clamp(x0[i], nlp.variable_lower()[i], nlp.variable_upper()[i]);
    std::vector<double> g0(m, 0.0);
    try {
      nlp.constraints(z.data(), g0.data());
    } catch (const std::exception&) {
    }
    slack_of.assign(m, -1);
    for (int j = 0; j < m; ++j) {
      if (nlp.constraint_lower()[j] == nlp.constraint_upper()[j]) continue;
      slack_of[j] = static_cast<int>(z.size());
      slack_row.push_back(j);
      const double v = std::isfinite(g0[j]) ? g0[j] : 0.0;
      z.push_back(std::clamp(v, nlp.constraint_lower()[j], nlp.constraint_upper()[j]));
    }
    lambda_size_check();
    if (kind == Objective::shifted_sqrt) detect_objective_pattern();
    g.assign(m, 0.0);
    grad.assign(n, 0.0);
    jac.assign(nlp.jacobian_nonzeros(), 0.0);
    build();
  }

  void lambda_size_check() {
    if (owner.lambda.size() != static_cast<size_t>(m)) owner.lambda.assign(m, 0.0);
  }

  // The NLP gives no sparsity of grad f: it is taken from grad f at the start and at a nearby
  // point, and from the objective's Hessian (sigma = 1, lambda = 0) there. A later non-zero
  // outside it is noticed at every evaluation and widens it (see solve).
  void detect_objective_pattern() {
    in_obj.assign(n, 0);
    std::vector<double> gf(n), lam(m, 0.0), h(nlp.hessian_nonzeros());
    std::vector<double> x1(z.begin(), z.begin() + n);
    for (int i = 0; i < n; ++i) {
      const double step = 1e-3 * std::max(1.0, std::abs(x1[i])) * ((i % 2) ? 1 : -1);
      x1[i] = std::clamp(x1[i] + step, nlp.variable_lower()[i], nlp.variable_upper()[i]);
    }
    for (const double* x : {z.data(), x1.data()}) {
      try {
        nlp.objective_gradient(x, gf.data());
        for (int i = 0; i < n; ++i)
          if (gf[i] != 0) in_obj[i] = 1;
        nlp.hessian(x, 1.0, lam.data(), h.data());
        for (int k = 0; k < nlp.hessian_nonzeros(); ++k)
          if (h[k] != 0) in_obj[nlp.hessian_rows()[k]] = in_obj[nlp.hessian_cols()[k]] = 1;
      } catch (const std::exception&) {
      }
    }
    obj_cols.clear();
    for (int i = 0; i < n; ++i)
      if (in_obj[i]) obj_cols.push_back(i);
  }

  template <class F>
  class Cost : public ceres::CostFunction {
   public:
    Cost(int blocks, F f) : f_(std::move(f)) {
      set_num_residuals(1);
      mutable_parameter_block_sizes()->assign(blocks, 1);
    }
    bool Evaluate(double const* const* p, double* r, double** J) const override {
      const UpperVectorStateGuard guard;
      return f_(p, r, J);
    }

   private:
    F f_;
  };
  template <class F>
  static ceres::CostFunction* cost(int blocks, F f) {
    return new Cost<F>(blocks, std::move(f));
  }

  // r_j = sqrt(rho) (g_j - t_j + lambda_j / rho)
  // With a model set, the row is linearised at the model's centre, g0 + J0 (x - centre), and
  // weighted by the model's rho and lambda.
  bool row(int j, double const* const* p, double* r, double** J) const {
    if (!linear && (bad || (J && !have_jac))) return false;
    const double rho = linear ? model.rho : owner.rho;
    const double lam = linear ? model.lambda[j] : owner.lambda[j];
    const double sq = std::sqrt(rho);
    const int nc = static_cast<int>(row_cols[j].size());
    const double t = slack_of[j] >= 0 ? p[nc][0] : nlp.constraint_lower()[j];
    const auto& vals = linear ? row_vals0[j] : row_vals[j];
    double gj = g[j];
    if (linear) {
      gj = g0[j];
      for (int b = 0; b < nc; ++b) gj += vals[b] * (p[b][0] - model.center[row_cols[j][b]]);
    }
    r[0] = sq * (gj - t + lam / rho);
    if (J) {
      for (int b = 0; b < nc; ++b)
        if (J[b]) J[b][0] = sq * vals[b];
      if (slack_of[j] >= 0 && J[nc]) J[nc][0] = -sq;
    }
    return true;
  }
  // The linearised c at the current z (model mode).
  std::vector<double> linear_residual() const {
    std::vector<double> c(m);
    for (int j = 0; j < m; ++j) {
      double gj = g0[j];
      for (size_t b = 0; b < row_cols[j].size(); ++b)
        gj += row_vals0[j][b] * (z[row_cols[j][b]] - model.center[row_cols[j][b]]);
      c[j] = gj - (slack_of[j] >= 0 ? z[slack_of[j]] : nlp.constraint_lower()[j]);
    }
    return c;
  }
  // r_0 = sqrt(2 (f - f_low))
  bool objective_row(double* r, double** J) const {
    if (bad || (J && !have_jac)) return false;
    const double d = f - owner.f_low;
    if (!(d > 0)) return false;  // below the running lower bound: Ceres rejects the step
    r[0] = std::sqrt(2 * d);
    if (J)
      for (size_t b = 0; b < obj_cols.size(); ++b)
        if (J[b]) J[b][0] = grad[obj_cols[b]] / r[0];
    return true;
  }
  // Row i of R d + w: constant Jacobian, no NLP evaluation.
  bool model_row(int i, double const* const* p, double* r, double** J) const {
    const auto& cols = model_cols[i];
    const auto& vals = model_vals[i];
    double v = model.offset[i];
    for (size_t b = 0; b < cols.size(); ++b) v += vals[b] * (p[b][0] - model.center[cols[b]]);
    r[0] = v;
    if (J)
      for (size_t b = 0; b < cols.size(); ++b)
        if (J[b]) J[b][0] = vals[b];
    return true;
  }

  template <class F>
  void timed(bool derivative, F&& fn) {
    const auto t = Clock::now();
    fn();
    const double dt = std::chrono::duration<double>(Clock::now() - t).count();
    eval_seconds += dt;
    if (derivative) derivative_seconds += dt;
  }
  static bool finite(const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double a) { return std::isfinite(a); });
  }

  // Evaluates the NLP at the variables in z, once per point.
  void refresh(bool jacobians) {
    if (!have_vals || !std::equal(cx.begin(), cx.end(), z.begin())) {
      cx.assign(z.begin(), z.begin() + n);
      have_vals = have_jac = bad = false;
      ++evaluations;
      try {
        timed(false, [&] {
          nlp.constraints(cx.data(), g.data());
          f = nlp.objective(cx.data());
        });
        bad = !finite(g) || !std::isfinite(f);
      } catch (const std::exception&) {
        bad = true;  // reported to Ceres as a failed evaluation: it shrinks the step
      }
      have_vals = true;
    }
    if (jacobians && !have_jac && !bad) {
      try {
        timed(true, [&] {
          nlp.jacobian(cx.data(), jac.data());
          if (kind != Objective::none) nlp.objective_gradient(cx.data(), grad.data());
        });
        bad = !finite(jac) || !finite(grad);
      } catch (const std::exception&) {
        bad = true;
      }
      if (!bad) {
        for (int j = 0; j < m; ++j) std::fill(row_vals[j].begin(), row_vals[j].end(), 0.0);
        for (size_t k = 0; k < jac.size(); ++k) row_vals[entry_pos[k].first][entry_pos[k].second] += jac[k];
        if (kind == Objective::shifted_sqrt)
          for (int i = 0; i < n; ++i)
            if (grad[i] != 0 && !in_obj[i]) missed.push_back(i);
        have_jac = true;
      }
    }
  }
  void PrepareForEvaluation(bool jacobians, bool) override {
    const UpperVectorStateGuard guard;
    if (!linear) refresh(jacobians);  // a linearised problem needs no NLP evaluation
  }

  void build() {
    ceres::Problem::Options po;
    po.evaluation_callback = this;
    problem = std::make_unique<ceres::Problem>(po);
    held.assign(z.size(), 0);
    std::vector<double*> blocks;
    for (int j = 0; j < m; ++j) {
      blocks.clear();
      for (int c : row_cols[j]) blocks.push_back(&z[c]);
      if (slack_of[j] >= 0) blocks.push_back(&z[slack_of[j]]);
      if (blocks.empty()) continue;  // a constant row: nothing can change it
      problem->AddResidualBlock(
          cost(static_cast<int>(blocks.size()),
               [this, j](double const* const* p, double* r, double** J) { return row(j, p, r, J); }),
          nullptr, blocks);
    }
    if (kind == Objective::shifted_sqrt && !obj_cols.empty()) {
      blocks.clear();
      for (int c : obj_cols) blocks.push_back(&z[c]);
      problem->AddResidualBlock(
          cost(static_cast<int>(blocks.size()),
               [this](double const* const*, double* r, double** J) { return objective_row(r, J); }),
          nullptr, blocks);
    }
    if (kind == Objective::model)
      for (size_t i = 0; i < model_cols.size(); ++i) {
        if (model_cols[i].empty()) continue;
        blocks.clear();
        for (int c : model_cols[i]) blocks.push_back(&z[c]);
        problem->AddResidualBlock(cost(static_cast<int>(blocks.size()),
                                       [this, i](double const* const* p, double* r, double** J) {
                                         return model_row(static_cast<int>(i), p, r, J);
                                       }),
                                  nullptr, blocks);
      }
    for (size_t idx = 0; idx < z.size(); ++idx) {
      double* p = &z[idx];
      const double lo = lower(static_cast<int>(idx)), hi = upper(static_cast<int>(idx));
      if (!problem->HasParameterBlock(p)) continue;
      if (lo == hi) {
        problem->SetParameterBlockConstant(p);
        continue;
      }
      if (has_bound(lo)) problem->SetParameterLowerBound(p, 0, lo);
      if (has_bound(hi)) problem->SetParameterUpperBound(p, 0, hi);
    }
  }

  // Gradient over z of half the sum of squares: with the true objective and rows (inner =
  // false), grad f + J^T mu on x and -mu on the slacks, mu = lambda + rho c; or of the problem
  // Ceres actually minimises (inner = true), which differs in model mode.
  std::vector<double> gradient_z(const std::vector<double>& mu_in, bool inner) {
    std::vector<double> gz(z.size(), 0.0);
    if (inner && linear) {
      const std::vector<double> c = linear_residual();
      for (int j = 0; j < m; ++j) {
        const double mu = model.lambda[j] + model.rho * c[j];
        for (size_t b = 0; b < row_cols[j].size(); ++b) gz[row_cols[j][b]] += row_vals0[j][b] * mu;
        if (slack_of[j] >= 0) gz[slack_of[j]] -= mu;
      }
      for (size_t i = 0; i < model_cols.size(); ++i) {  // R^T (R d + w)
        double r = model.offset[i];
        for (size_t b = 0; b < model_cols[i].size(); ++b)
          r += model_vals[i][b] * (z[model_cols[i][b]] - model.center[model_cols[i][b]]);
        for (size_t b = 0; b < model_cols[i].size(); ++b) gz[model_cols[i][b]] += model_vals[i][b] * r;
      }
      return gz;
    }
    refresh(true);
    if (bad) return gz;
    if (kind != Objective::none) std::copy(grad.begin(), grad.end(), gz.begin());
    for (size_t k = 0; k < jac.size(); ++k)
      gz[nlp.jacobian_cols()[k]] += jac[k] * mu_in[nlp.jacobian_rows()[k]];
    for (int j = 0; j < m; ++j)
      if (slack_of[j] >= 0) gz[slack_of[j]] -= mu_in[j];
    return gz;
  }
  std::vector<double> constraint_residual() {
    refresh(false);
    std::vector<double> c(m);
    for (int j = 0; j < m; ++j) c[j] = g[j] - (slack_of[j] >= 0 ? z[slack_of[j]] : nlp.constraint_lower()[j]);
    return c;
  }
  std::vector<double> multiplier_estimate() {
    const std::vector<double> c = constraint_residual();
    std::vector<double> mu(m);
    for (int j = 0; j < m; ++j) mu[j] = owner.lambda[j] + owner.rho * c[j];
    return mu;
  }
  double lower(int idx) const {
    return idx < n ? nlp.variable_lower()[idx] : nlp.constraint_lower()[slack_row[idx - n]];
  }
  double upper(int idx) const {
    return idx < n ? nlp.variable_upper()[idx] : nlp.constraint_upper()[slack_row[idx - n]];
  }

  // Ceres handles bounds by clamping its Levenberg-Marquardt step to the box. When the step
  // pushes a variable that sits on a bound outwards, the clamped step is poor, the trust region
  // shrinks, and Ceres creeps along the projected gradient until its function tolerance stops
  // it, far from stationarity. So the binding bounds are held explicitly: before each Ceres
  // run a block on a bound whose gradient points out of the box is made constant, and a held
  // one whose gradient points inwards is released. True if that set changed.
  bool update_active_set() {
    const std::vector<double> gz = gradient_z(multiplier_estimate(), true);
    if (bad) return false;
    bool changed = false;
    for (size_t idx = 0; idx < z.size(); ++idx) {
      double* p = &z[idx];
      const double lo = lower(static_cast<int>(idx)), hi = upper(static_cast<int>(idx));
      if (lo == hi || !problem->HasParameterBlock(p)) continue;
      const bool hold =
          (has_bound(lo) && z[idx] <= lo && gz[idx] > 0) || (has_bound(hi) && z[idx] >= hi && gz[idx] < 0);
      if (hold == static_cast<bool>(held[idx])) continue;
      held[idx] = hold;
      changed = true;
      if (hold)
        problem->SetParameterBlockConstant(p);
      else
        problem->SetParameterBlockVariable(p);
    }
    return changed;
  }

  ceres::Solver::Options solver_options() const {
    ceres::Solver::Options o;
    o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
      o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      o.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
    } else if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)) {
      o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      o.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
    } else {
      o.linear_solver_type = ceres::DENSE_QR;
    }
    o.logging_type = ceres::SILENT;
    o.minimizer_progress_to_stdout = false;
    o.num_threads = 1;
    o.function_tolerance = 1e-15;
    o.parameter_tolerance = 1e-15;
    return o;
  }

  CeresLeastSquares& owner;
  Nlp& nlp;
  int n, m;
  Objective kind;
  std::vector<double> z;  // variables, then slacks
  std::vector<int> slack_of, slack_row;
  std::vector<char> held;  // blocks held on a bound
  std::vector<std::vector<int>> row_cols;
  std::vector<std::pair<int, int>> entry_pos;
  std::vector<std::vector<double>> row_vals;
  std::vector<char> in_obj;
  std::vector<int> obj_cols, missed;
  Model model;
  bool linear = false;  // rows linearised at the model's centre
  std::vector<double> g0;
  std::vector<std::vector<double>> row_vals0;
  std::vector<std::vector<int>> model_cols;
  std::vector<std::vector<double>> model_vals;
  std::vector<double> cx, g, grad, jac;
  double f = 0;
  bool have_vals = false, have_jac = false, bad = false;
  std::unique_ptr<ceres::Problem> problem;
  double eval_seconds = 0, derivative_seconds = 0;
  int evaluations = 0;
};

CeresLeastSquares::CeresLeastSquares(Nlp& nlp, const std::vector<double>& x0, Objective objective)
    : impl_(std::make_unique<Impl>(*this, nlp, x0, objective)) {}

CeresLeastSquares::~CeresLeastSquares() = default;

void CeresLeastSquares::set_model(Model model) {
  Impl& d = *impl_;
  const size_t nz = d.z.size();
  d.model_cols.assign(nz, {});
  d.model_vals.assign(nz, {});
  for (size_t k = 0; k < model.rows.size(); ++k) {
    d.model_cols[model.rows[k]].push_back(model.cols[k]);
    d.model_vals[model.rows[k]].push_back(model.values[k]);
  }
  d.model = std::move(model);
  // The rows are linearised at the centre, which becomes the current point.
  std::copy(d.model.center.begin(), d.model.center.end(), d.z.begin());
  d.linear = false;
  d.refresh(true);
  d.g0 = d.g;
  d.row_vals0 = d.row_vals;
  d.linear = true;
  d.build();
}

double CeresLeastSquares::model_cost() const {
  const Impl& d = *impl_;
  double cost = 0;
  for (size_t i = 0; i < d.model_cols.size(); ++i) {
    double r = d.model.offset[i];
    for (size_t b = 0; b < d.model_cols[i].size(); ++b)
      r += d.model_vals[i][b] * (d.z[d.model_cols[i][b]] - d.model.center[d.model_cols[i][b]]);
    cost += 0.5 * r * r;
  }
  const std::vector<double> c = d.linear_residual();
  for (int j = 0; j < d.m; ++j) {
    const double r = c[j] + d.model.lambda[j] / d.model.rho;
    cost += 0.5 * d.model.rho * r * r;
  }
  return cost;
}

std::vector<double> CeresLeastSquares::linearised_residual() const { return impl_->linear_residual(); }

std::vector<int> CeresLeastSquares::slack_index() const { return impl_->slack_of; }

CeresLeastSquares::Inner CeresLeastSquares::solve(int max_iterations, double gradient_tolerance) {
  Impl& d = *impl_;
  d.lambda_size_check();
  Inner r;
  int widened = 0;
  // Runs repeat while the set of held bounds changes (see update_active_set).
  for (int pass = 0; pass < 20 && r.iterations < max_iterations; ++pass) {
    const bool changed = d.update_active_set();
    if (pass > 0 && !changed && d.missed.empty()) break;
    ceres::Solver::Options o = d.solver_options();
    // A linearised (quadratic) problem: the Gauss-Newton step is exact, start without damping.
    // Its cost carries large constants (|w|^2), so Ceres's relative function tolerance would
    // stop it early; only the gradient tolerance and the iteration limit apply.
    if (d.linear) o.initial_trust_region_radius = 1e16, o.function_tolerance = 0;
    o.max_num_iterations = max_iterations - r.iterations;
    o.gradient_tolerance = gradient_tolerance;
    StopOnInterrupt stop;
    o.callbacks.push_back(&stop);
    ceres::Solver::Summary s;
    d.missed.clear();
    ceres::Solve(o, d.problem.get(), &s);
    d.have_vals = false;  // Ceres leaves z at its final point; evaluate there afresh
    r.iterations += std::max(0, static_cast<int>(s.iterations.size()) - 1);
    r.usable = s.IsSolutionUsable();
    r.converged = s.termination_type == ceres::CONVERGENCE;
    r.message = s.message;
    if (!r.usable || interrupt_requested()) break;
    if (!d.missed.empty() && widened++ < 3) {
      // grad f had a non-zero outside the detected pattern: widen it and solve again.
      for (int i : d.missed) d.in_obj[i] = 1;
      d.obj_cols.clear();
      for (int i = 0; i < d.n; ++i)
        if (d.in_obj[i]) d.obj_cols.push_back(i);
      d.build();
      continue;
    }
    d.missed.clear();
  }
  d.have_vals = false;
  return r;
}

std::vector<double> CeresLeastSquares::x() const {
  return std::vector<double>(impl_->z.begin(), impl_->z.begin() + impl_->n);
}
std::vector<double> CeresLeastSquares::state() const { return impl_->z; }
void CeresLeastSquares::set_state(const std::vector<double>& z) {
  Impl& d = *impl_;
  for (size_t idx = 0; idx < d.z.size(); ++idx)
    d.z[idx] = std::clamp(z[idx], d.lower(static_cast<int>(idx)), d.upper(static_cast<int>(idx)));
  d.have_vals = false;
}

void CeresLeastSquares::bounds(std::vector<double>& lower, std::vector<double>& upper) const {
  const Impl& d = *impl_;
  lower.resize(d.z.size());
  upper.resize(d.z.size());
  for (size_t idx = 0; idx < d.z.size(); ++idx) {
    lower[idx] = d.lower(static_cast<int>(idx));
    upper[idx] = d.upper(static_cast<int>(idx));
  }
}

double CeresLeastSquares::objective() {
  impl_->refresh(false);
  return impl_->bad ? INFINITY : impl_->f;
}

std::vector<double> CeresLeastSquares::residual() { return impl_->constraint_residual(); }

double CeresLeastSquares::penalty() {
  const std::vector<double> c = impl_->constraint_residual();
  if (impl_->bad) return INFINITY;
  double p = 0;
  for (size_t j = 0; j < c.size(); ++j) p += lambda[j] * c[j] + 0.5 * rho * c[j] * c[j];
  return p;
}

std::vector<double> CeresLeastSquares::lagrangian_gradient(const std::vector<double>& mu) {
  return impl_->gradient_z(mu, false);
}

double CeresLeastSquares::projected_gradient(const std::vector<double>& mu, int* worst_index) {
  Impl& d = *impl_;
  const std::vector<double> gz = d.gradient_z(mu, false);
  if (d.bad) return INFINITY;
  double worst = 0;
  for (size_t idx = 0; idx < d.z.size(); ++idx) {
    const double lo = d.lower(static_cast<int>(idx)), hi = d.upper(static_cast<int>(idx));
    if (lo == hi) continue;
    const double v = d.z[idx];
    const double pg = std::abs(v - std::clamp(v - gz[idx], lo, hi));
    if (pg > worst) {
      worst = pg;
      if (worst_index) *worst_index = static_cast<int>(idx);
    }
  }
  return worst;
}

std::string CeresLeastSquares::linear_solver() const {
  const auto o = impl_->solver_options();
  if (o.linear_solver_type == ceres::DENSE_QR) return "DENSE_QR";
  return std::string("SPARSE_NORMAL_CHOLESKY/") +
         (o.sparse_linear_algebra_library_type == ceres::SUITE_SPARSE ? "SUITE_SPARSE" : "EIGEN_SPARSE");
}
double CeresLeastSquares::eval_seconds() const { return impl_->eval_seconds; }
double CeresLeastSquares::derivative_seconds() const { return impl_->derivative_seconds; }
int CeresLeastSquares::evaluations() const { return impl_->evaluations; }

std::vector<double> ceres_feasibility(Nlp& nlp, const std::vector<double>& x0, bool quiet, double* before,
                                      double* after) {
  const auto start = Clock::now();
  const double v0 = max_violation(nlp, x0);
  CeresLeastSquares ls(nlp, x0, CeresLeastSquares::Objective::none);
  ls.rho = 1.0;
  const auto inner = ls.solve(200, 1e-14);
  std::vector<double> x = ls.x();
  double v1 = inner.usable ? max_violation(nlp, x) : INFINITY;
  const bool improved = std::isfinite(v1) && v1 < v0;
  if (!improved) x = x0, v1 = v0;
  if (before) *before = v0;
  if (after) *after = v1;
  if (!quiet)
    std::fprintf(stderr, "presolve ceres-feasibility: max violation %.3e -> %.3e (%d iterations, %.3f s%s)\n",
                 v0, v1, inner.iterations, std::chrono::duration<double>(Clock::now() - start).count(),
                 improved ? "" : "; no improvement, the guess is kept");
  return x;
}

}  // namespace lobatto

LOBATTO_REGISTER_PRESOLVE("ceres-feasibility",
                          "least-squares constraint violation (Levenberg-Marquardt, Ceres) from the guess",
                          lobatto::ceres_feasibility);
