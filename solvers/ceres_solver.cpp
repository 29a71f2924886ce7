// The ceres back end, two methods over the same least-squares machinery (option method=):
//   sqp (default): sequential quadratic programming whose QPs Ceres solves as bound-constrained
//     linear least squares, globalised by a filter line search, with a Ceres least-squares
//     restoration phase (see solve_sqp below). It is the one that solves the lunar transfer
//     from the paper's guess (docs/solvers.md);
//   al: an augmented-Lagrangian (AL) method, Conn-Gould-Toint / Birgin-Martinez style, whose
//     subproblems Ceres Solver solves as bound-constrained nonlinear least squares.
//
// method=al:
// Problem: min f(x) s.t. g_l <= g(x) <= g_u, x_l <= x <= x_u. A ranged row (g_l < g_u) gets a
// slack s_j in [g_l, g_u]; with t_j = s_j there and t_j = g_l on an equality row, the
// constraints are c(z) = g(x) - t = 0, z = (x, s). Outer iteration k minimises, over z within
// its bounds,
//     L_A(z) = f(x) + lambda^T c + (rho/2) |c|^2 = f(x) + (rho/2) |c + lambda/rho|^2 + const,
// to a projected-gradient tolerance omega_k (0.1, 0.01, ... down to dual_tol/10), then sets
// lambda <- lambda + rho c (safeguarded to |lambda| <= 1e12) and rho <- 10 rho when max|c| did not
// fall by a factor 4. It stops, "optimal", when max|c| <= constraint_tol and the projected
// gradient of the Lagrangian f + lambda^T c is <= dual_tol. Multipliers: the final lambda; the
// first are the least-squares estimate at the starting point (min |grad f + C^T lambda| over the
// free variables), so that a start at or near a KKT point is not pulled away by weak penalties.
// Ceres minimises (1/2) sum r_i^2, so the constraint part is the residuals
// r_j = sqrt(rho) (c_j + lambda_j/rho). How the objective enters, option objective=:
//
//  model (default): a Gauss-Newton model. The subproblem is minimised by trust-region Newton
//    steps; each step is one Ceres solve of the quadratic model of L_A at z_k,
//        grad f^T d + (1/2) d^T (H + sigma C^T C + delta I) d  +  (rho_m/2) |c_k + C d + lambda_m/rho_m|^2,
//    H the exact Hessian of the Lagrangian at mu = lambda + rho c_k, C = dc/dz the exact sparse
//    Jacobian, the first term as residuals R d + w with R^T R its matrix (sparse Cholesky) and
//    R^T w = grad f, rho_m = rho - sigma, lambda_m = lambda + sigma c_k: together exactly Newton's
//    model H + rho C^T C of L_A plus the Levenberg-Marquardt term delta I (sigma only moves
//    curvature across the constraints from one sum of squares to the other, so that the first
//    is positive definite). A step is kept when L_A falls by at least 1% of the model's
//    prediction, after a second-order correction back towards the curved constraints if that
//    helps; delta follows the ratio of actual to predicted decrease.
//    Limits: positive definiteness may need a large delta far from a solution (slow, gradient-
//    like steps there). Each step is a fresh Ceres solve, and Ceres redoes the symbolic analysis
//    of its normal equations every time, over the rows of R, which carry the Cholesky fill-in:
//    that dominates on large NLPs (the lunar transfer, 2332 variables: about a minute per outer
//    iteration, against Ipopt's second for the whole solve). Fine for small and medium meshes.
//
//  sqrt: the shifted square root r_0 = sqrt(2 (f - f_low)), d r_0/dx = grad f / r_0, with
//    f_low = f(x_k) - max(1, |f(x_k)|) reset every outer iteration (a trial point with f <= f_low
//    is a failed evaluation, Ceres shrinks its step), and Ceres's own Levenberg-Marquardt on the
//    nonlinear residuals. Half the sum of squares is L_A exactly, so the subproblem's stationary
//    points are right, but Ceres's model Hessian is only J^T J: rho C^T C plus a spurious
//    rank-one grad f grad f^T / (4 (f - f_low)); the curvature of the Lagrangian never enters.
//    Along the constraints that is a trust-region gradient method: linear convergence, slow
//    where the optimum is set by second-order information (minimum time with a free control
//    profile, e.g. the brachistochrone), many inner iterations for tight tolerances.
//
// Both: bounds are Ceres parameter bounds, one parameter block per variable and slack, one
// residual block per constraint row (see solvers/ceres_feasibility.h); Ceres's projection of
// its step onto the box stalls on binding bounds, so those are held explicitly. Exact
// derivatives only: no numeric differentiation anywhere.
#include "solvers/ceres_solver.h"

#include <ceres/version.h>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "framework/errors.h"
#include "framework/interrupt.h"
#include "solvers/ceres_feasibility.h"
#include "solvers/option_text.h"
#include "solvers/solver_registry.h"

namespace lobatto {

namespace {

using Clock = std::chrono::steady_clock;
using LsObjective = CeresLeastSquares::Objective;

struct Config {
  int max_outer = 30, max_inner = 200;
  double constraint_tol = 1e-8, dual_tol = 1e-6, penalty0 = 10, qp_penalty = 1e7;
  bool model = true;
  bool sqp = true;  // method=sqp (the default) or al
  bool outer_given = false;
};

const std::vector<std::string>& option_keys() {
  static const std::vector<std::string> k = {"method",   "max_outer", "max_inner",  "constraint_tol",
                                             "dual_tol", "penalty0",  "qp_penalty", "objective"};
  return k;
}

double positive(const std::string& key, const std::string& v) {
  std::istringstream in(v);
  double d;
  if (!(in >> d) || !(in >> std::ws).eof() || !std::isfinite(d) || d <= 0)
    throw InputError("ceres option '" + key + "' takes a positive number, got '" + v + "'");
  return d;
}

int count(const std::string& key, const std::string& v) {
  const double d = positive(key, v);
  if (d != std::floor(d) || d > 1e9)
    throw InputError("ceres option '" + key + "' takes a positive integer, got '" + v + "'");
  return static_cast<int>(d);
}

Config parse(const SolverOptions& options) {
  Config c;
  std::vector<std::string> al_only, sqp_only;  // options given that only one method reads
  for (const auto& [k, v] : options.values) {
    if (k == "penalty0" || k == "objective") al_only.push_back(k);
    if (k == "qp_penalty") sqp_only.push_back(k);
    if (k == "max_outer")
      c.max_outer = count(k, v), c.outer_given = true;
    else if (k == "max_inner")
      c.max_inner = count(k, v);
    else if (k == "constraint_tol")
      c.constraint_tol = positive(k, v);
    else if (k == "dual_tol")
      c.dual_tol = positive(k, v);
    else if (k == "penalty0")
      c.penalty0 = positive(k, v);
    else if (k == "qp_penalty")
      c.qp_penalty = positive(k, v);
    else if (k == "method") {
      if (v != "al" && v != "sqp") throw InputError("ceres option 'method' takes al or sqp, got '" + v + "'");
      c.sqp = v == "sqp";
    } else if (k == "objective") {
      if (v != "model" && v != "sqrt")
        throw InputError("ceres option 'objective' takes model or sqrt, got '" + v + "'");
      c.model = v == "model";
    } else {
      throw InputError("unknown ceres option '" + k + "'; valid: " + join_names(option_keys()));
    }
  }
  if (c.sqp && !al_only.empty())
    throw InputError(
        "ceres option '" + al_only[0] +
        "' is for method=al (add --solver-option method=al); method=sqp, the default, does not read it");
  if (!c.sqp && !sqp_only.empty())
    throw InputError("ceres option '" + sqp_only[0] + "' is for method=sqp; method=al does not read it");
  if (c.sqp && !c.outer_given) c.max_outer = 500;  // one QP per iteration, not one subproblem
  return c;
}

// The options of option_keys() this solve runs with, defaults included; those the method does
// not read (penalty0 and objective for sqp, qp_penalty for al) are left out.
std::map<std::string, std::string> options_in_force(const Config& c) {
  std::map<std::string, std::string> in_force = {{"method", c.sqp ? "sqp" : "al"},
                                                 {"max_outer", std::to_string(c.max_outer)},
                                                 {"max_inner", std::to_string(c.max_inner)},
                                                 {"constraint_tol", option_text(c.constraint_tol)},
                                                 {"dual_tol", option_text(c.dual_tol)}};
  if (c.sqp) {
    in_force["qp_penalty"] = option_text(c.qp_penalty);
  } else {
    in_force["penalty0"] = option_text(c.penalty0);
    in_force["objective"] = c.model ? "model" : "sqrt";
  }
  return in_force;
}

double inf_norm(const std::vector<double>& v) {
  double m = 0;
  for (double a : v) m = std::max(m, std::abs(a));
  return m;
}

// The quadratic model of the augmented Lagrangian L_A = f + lambda^T c + (rho/2)|c|^2 at the
// current z = (x, s), as residuals for CeresLeastSquares::set_model. Its Hessian is
//     H + rho C^T C + delta I,   H the Hessian of the Lagrangian f + mu^T g, mu = lambda + rho c,
// C = dc/dz: exactly Newton's model of L_A (c's own curvature sits in H through mu) plus a
// Levenberg-Marquardt term. Least squares needs it as a sum of squares, so it is split
//     (H + sigma C^T C + delta I)  +  (rho - sigma) C^T C,
// the first factored as R^T R (sparse Cholesky, AMD ordering), the second being the rows'
// residuals with weight rho_m = rho - sigma and lambda_m = lambda + sigma c (same gradient).
// sigma runs 0, rho/1e4 ... rho/2 to the first that makes the first part positive definite (by
// Finsler's lemma one exists, with a large enough rho, where the reduced Hessian is); if none
// does, delta grows. Fixed variables (x_l = x_u) are left out, with a unit diagonal.
class ModelBuilder {
 public:
  ModelBuilder(Nlp& nlp, std::vector<int> slack_of, int nz)
      : nlp_(nlp),
        n_(nlp.num_variables()),
        m_(nlp.num_constraints()),
        nz_(nz),
        slack_of_(std::move(slack_of)) {}

  // hessian_mu: the multipliers of H if not lambda + rho c (method=sqp: the current estimate).
  // pinned (method=sqp): entries of z on a bound the Lagrangian's gradient pushes against, whose
  // curvature the QP does not need (a unit diagonal instead, as for fixed variables): without
  // this their negative curvature would ask for a shift that damps the free directions too.
  bool build(const std::vector<double>& z, const std::vector<double>& c, const std::vector<double>& lambda,
             double rho, double delta, CeresLeastSquares::Model& out, NlpResult& timing,
             const std::vector<double>* hessian_mu = nullptr, const std::vector<char>* pinned = nullptr) {
    std::vector<double> mu(m_);
    for (int j = 0; j < m_; ++j) mu[j] = hessian_mu ? (*hessian_mu)[j] : lambda[j] + rho * c[j];
    std::vector<double> h(nlp_.hessian_nonzeros()), jv(nlp_.jacobian_nonzeros()), g(n_);
    const auto t = Clock::now();
    evaluation_failed_ = true;  // until the derivatives are in and finite
    try {
      nlp_.hessian(z.data(), 1.0, mu.data(), h.data());
      nlp_.jacobian(z.data(), jv.data());
      nlp_.objective_gradient(z.data(), g.data());
    } catch (const std::exception&) {
      return false;
    }
    for (double v : h)
      if (!std::isfinite(v)) return false;
    for (double v : jv)
      if (!std::isfinite(v)) return false;
    evaluation_failed_ = false;
    const double dt = std::chrono::duration<double>(Clock::now() - t).count();
    timing.eval_seconds += dt;
    timing.derivative_seconds += dt;
    using Sparse = Eigen::SparseMatrix<double>;
    auto fixed = [&](int i) { return i < n_ && nlp_.variable_lower()[i] == nlp_.variable_upper()[i]; };
    auto flat = [&](int i) { return fixed(i) || (pinned && (*pinned)[i]); };
    std::vector<Eigen::Triplet<double>> tr;
    for (size_t k = 0; k < h.size(); ++k) {
      if (!flat(nlp_.hessian_rows()[k]) && !flat(nlp_.hessian_cols()[k]))
        tr.emplace_back(nlp_.hessian_rows()[k], nlp_.hessian_cols()[k], h[k]);
    }
    for (int i = 0; i < nz_; ++i)
      if (flat(i)) tr.emplace_back(i, i, 1.0);
    Sparse H(nz_, nz_), I(nz_, nz_);
    H.setFromTriplets(tr.begin(), tr.end());
    const Sparse C = constraint_jacobian(jv, [&](int i) { return !fixed(i); });
    C_ = C;
    I.setIdentity();
    const Sparse CtC = Sparse(C.transpose() * C).triangularView<Eigen::Lower>();
    Eigen::SimplicialLLT<Sparse, Eigen::Lower, Eigen::AMDOrdering<int>> llt;
    double sigma = 0;
    bool ok = false;
    for (double share : {0.0, 1e-4, 1e-3, 1e-2, 1e-1, 0.5}) {
      sigma = share * rho;
      llt.compute(Sparse(H + sigma * CtC + delta * I));
      if ((ok = llt.info() == Eigen::Success)) break;
    }
    if (!ok) return false;
    // P A P^T = L L^T, so d^T A d = |L^T P d|^2: R = L^T P, and R^T w = g for w = L^-1 P g.
    const Sparse L = llt.matrixL();
    const Sparse R = Sparse(L.transpose()) * llt.permutationP();
    Eigen::VectorXd gz = Eigen::VectorXd::Zero(nz_);
    for (int i = 0; i < n_; ++i)
      if (!fixed(i)) gz[i] = g[i];
    gz_ = gz;
    const Eigen::VectorXd w = llt.matrixL().solve(llt.permutationP() * gz);
    out = {};
    out.center = z;
    for (int col = 0; col < R.outerSize(); ++col)
      for (Sparse::InnerIterator it(R, col); it; ++it) {
        out.rows.push_back(static_cast<int>(it.row()));
        out.cols.push_back(static_cast<int>(it.col()));
        out.values.push_back(it.value());
      }
    out.offset.assign(w.data(), w.data() + nz_);
    out.rho = rho - sigma;
    out.lambda.resize(m_);
    for (int j = 0; j < m_; ++j) out.lambda[j] = lambda[j] + sigma * c[j];
    return true;
  }

  // Of the last model built: grad f^T d.
  double gradient_dot(const Eigen::VectorXd& d) const { return gz_.dot(d); }
  // The last build() failed because the derivatives could not be evaluated (an exception or a
  // non-finite value), not because no shift made the model positive definite.
  bool evaluation_failed() const { return evaluation_failed_; }

  // First-order multiplier estimate at z: the lambda minimising |grad f + C_F^T lambda| over the
  // free entries F of z (strictly inside their bounds), from (C_F C_F^T + eps I) lambda = -C_F g_F.
  // Starting the outer loop from zero multipliers instead makes the first subproblems trade
  // feasibility for objective (rho small), even from a feasible optimum.
  std::vector<double> least_squares_multipliers(const std::vector<double>& z,
                                                const std::vector<double>& lower,
                                                const std::vector<double>& upper, NlpResult& timing) {
    std::vector<double> jv(nlp_.jacobian_nonzeros()), g(n_);
    const auto t = Clock::now();
    try {
      nlp_.jacobian(z.data(), jv.data());
      nlp_.objective_gradient(z.data(), g.data());
    } catch (const std::exception&) {
      return {};
    }
    const double dt = std::chrono::duration<double>(Clock::now() - t).count();
    timing.eval_seconds += dt;
    timing.derivative_seconds += dt;
    auto free_entry = [&](int i) { return lower[i] < upper[i] && z[i] > lower[i] && z[i] < upper[i]; };
    using Sparse = Eigen::SparseMatrix<double>;
    const Sparse C = constraint_jacobian(jv, free_entry);
    Sparse I(m_, m_);
    I.setIdentity();
    Eigen::VectorXd gz = Eigen::VectorXd::Zero(nz_);
    for (int i = 0; i < n_; ++i)
      if (free_entry(i)) gz[i] = g[i];
    Eigen::SimplicialLDLT<Sparse> ldlt(Sparse(C * C.transpose() + 1e-10 * I));
    if (ldlt.info() != Eigen::Success) return {};
    const Eigen::VectorXd lambda = ldlt.solve(-(C * gz));
    if (!lambda.allFinite()) return {};
    return std::vector<double>(lambda.data(), lambda.data() + m_);
  }

  // Second-order correction: the least-norm dz with C dz = -e, C = dc/dz at the last model's
  // centre and e the part of c at the trial point that its linearisation misses. A step along
  // curved constraints violates them to second order, which the quadratic model cannot see
  // and a large rho magnifies; this moves the trial point back.
  std::vector<double> correction(const std::vector<double>& c) const {
    using Sparse = Eigen::SparseMatrix<double>;
    Sparse CCt = Sparse(C_ * C_.transpose());
    Sparse I(m_, m_);
    I.setIdentity();
    Eigen::SimplicialLDLT<Sparse> ldlt(Sparse(CCt + 1e-10 * I));
    if (ldlt.info() != Eigen::Success) return {};
    const Eigen::VectorXd y = ldlt.solve(-Eigen::Map<const Eigen::VectorXd>(c.data(), m_));
    const Eigen::VectorXd dz = C_.transpose() * y;
    if (!dz.allFinite()) return {};
    return std::vector<double>(dz.data(), dz.data() + nz_);
  }

 private:
  // C = dc/dz (m rows, variables then slacks, -1 for each row's slack) over the columns `keep`
  // accepts; the others are left out (zero).
  template <class Keep>
  Eigen::SparseMatrix<double> constraint_jacobian(const std::vector<double>& jv, Keep keep) const {
    std::vector<Eigen::Triplet<double>> tr;
    for (size_t k = 0; k < jv.size(); ++k)
      if (keep(nlp_.jacobian_cols()[k]))
        tr.emplace_back(nlp_.jacobian_rows()[k], nlp_.jacobian_cols()[k], jv[k]);
    for (int j = 0; j < m_; ++j)
      if (slack_of_[j] >= 0 && keep(slack_of_[j])) tr.emplace_back(j, slack_of_[j], -1.0);
    Eigen::SparseMatrix<double> C(m_, nz_);
    C.setFromTriplets(tr.begin(), tr.end());
    return C;
  }

  Nlp& nlp_;
  int n_, m_, nz_;
  std::vector<int> slack_of_;
  Eigen::SparseMatrix<double> C_;
  Eigen::VectorXd gz_;
  bool evaluation_failed_ = false;
};

// How a run ended, for the messages of both methods.
const char* outcome(SolveStatus status) {
  return status == SolveStatus::optimal           ? "converged"
         : status == SolveStatus::iteration_limit ? "max_outer reached"
         : status == SolveStatus::interrupted     ? "interrupted"
                                                  : "failed";
}

// method=sqp. Each iteration solves the stabilised QP  min g^T d + 1/2 d^T (H + delta I) d  subject
// to C d + c = (lambda+ - lambda) / rho_qp and the bounds, H the Hessian of the Lagrangian at the
// current multiplier estimate lambda, as one Ceres bound-constrained linear least-squares solve
// (the model of ModelBuilder with rho = rho_qp), whose multipliers are lambda+ = lambda +
// rho_qp (c + C d). delta is the smallest shift (after sigma C^T C, see ModelBuilder) that makes
// the QP convex, searched from a third of the last one, as Ipopt's inertia correction. The step
// is globalised by Ipopt's filter line search (Waechter & Biegler 2006) on the violation
// theta = |c|_1 and the objective: a trial point is acceptable when it improves either enough
// and is not dominated by the filter; Armijo on f when the step is mostly an objective step; a
// second-order correction (least-norm dz with C dz = -c(z + d)) when the full step raises
// theta. When the line search finds nothing, a restoration phase minimises |c|^2 within the
// bounds with Ceres's Levenberg-Marquardt from the current point (the feasibility presolve's
// problem), which is what Ceres does best. The multipliers move with the step,
// lambda + alpha (lambda+ - lambda).
class Sqp {
 public:
  // lambda0: the multipliers to start from (a warm start); null: the least-squares estimate.
  Sqp(Nlp& nlp, const std::vector<double>& x0, const SolverOptions& options, const Config& cfg,
      NlpResult& result, const std::vector<double>* lambda0)
      : nlp_(nlp),
        options_(options),
        cfg_(cfg),
        result_(result),
        m_(nlp.num_constraints()),
        ls_(nlp, x0, LsObjective::model),
        builder_(nlp, ls_.slack_index(), static_cast<int>(ls_.state().size())),
        nz_(static_cast<int>(ls_.state().size())),
        lo_(nz_),
        hi_(nz_) {
    ls_.bounds(lo_, hi_);
    lambda_ =
        lambda0 && static_cast<int>(lambda0->size()) == m_ ? *lambda0 : estimate_multipliers(ls_.state());
    if (lambda_.empty()) lambda_.assign(m_, 0.0);
  }

  // Iterates until converged, stopped or max_outer; result.status says which.
  void run() {
    result_.status = SolveStatus::iteration_limit;
    for (; it_ < cfg_.max_outer; ++it_)
      if (!iterate()) break;
  }

  // The returned point, its numbers and the message into result (start: when the solve began).
  void finish(Clock::time_point start) {
    // The numbers reported are those of the returned point (after the last accepted step).
    report_largest_dual();
    result_.iterations = it_;
    result_.x = ls_.x();
    result_.lambda = lambda_;
    result_.objective = nlp_.objective(result_.x.data());
    result_.max_violation = max_violation(nlp_, result_.x);
    result_.function_evaluations = ls_.evaluations() + restoration_evaluations_;
    result_.eval_seconds += ls_.eval_seconds() + restoration_seconds_;
    result_.derivative_seconds += ls_.derivative_seconds();
    result_.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    char buf[240];
    std::snprintf(
        buf, sizeof buf,
        "%d iterations (%d Ceres iterations, %d restorations), max |c| %.2e, dual %.2e, last shift %.1e (%s)",
        it_, inner_, restorations_, v_, dual_, delta_, ls_.linear_solver().c_str());
    result_.message = std::string("Ceres SQP (filter line search) ") + outcome(result_.status) + ", " + buf +
                      "; last: " + last_;
  }

 private:
  static constexpr double kGammaTheta = 1e-5, kGammaF = 1e-5, kEta = 1e-4;

  // One iteration from the current point; false when the solve stops there (result.status and
  // last_ say why).
  bool iterate() {
    if (interrupt_requested()) {
      result_.status = SolveStatus::interrupted;
      last_ = "interrupted";
      return false;
    }
    const std::vector<double> z = ls_.state(), c = ls_.residual();
    const double f0 = ls_.objective();
    if (!std::isfinite(f0)) {
      result_.status = SolveStatus::failed;
      last_ = "the NLP cannot be evaluated at the current point";
      return false;
    }
    const double theta0 = theta_of(c);
    if (!std::isfinite(theta_max_))
      theta_max_ = 1e4 * std::max(1.0, theta0), theta_min_ = 1e-4 * std::max(1.0, theta0);
    if (converged(z, c, f0)) return false;
    CeresLeastSquares::Inner qp;
    if (!solve_qp(z, c, qp)) return false;
    const std::vector<double> zq = ls_.state(), lin = ls_.linearised_residual();
    Eigen::VectorXd d(nz_);
    for (int k = 0; k < nz_; ++k) d[k] = zq[k] - z[k];
    std::vector<double> dlambda(m_);
    for (int j = 0; j < m_; ++j) dlambda[j] = cfg_.qp_penalty * lin[j];  // lambda+ - lambda
    const double gd = builder_.gradient_dot(d);
    std::vector<double> zt(nz_);
    bool f_step = false;
    if (!line_search(z, d, gd, theta0, f0, zt, f_step)) return restoration(z, theta0, f0);
    if (!f_step) filter_.emplace_back((1 - kGammaTheta) * theta0, f0 - kGammaF * theta0);
    ls_.set_state(zt);
    for (int j = 0; j < m_; ++j) lambda_[j] = std::clamp(lambda_[j] + alpha_ * dlambda[j], -1e12, 1e12);
    last_ = qp.message;
    return true;
  }

  // v_ and dual_ at z (c its residual) and the iteration's line; true, and status optimal, when
  // both are within the tolerances.
  bool converged(const std::vector<double>& z, const std::vector<double>& c, double f0) {
    v_ = inf_norm(c);
    dual_ = ls_.projected_gradient(lambda_);
    // The QP's multipliers carry its solution's error times rho_qp; the least-squares estimate at
    // z (min |grad f + C^T lambda| over the free variables) does not. Whichever certifies
    // stationarity better is kept, for the test below and the next Hessian.
    if (dual_ > cfg_.dual_tol) {
      std::vector<double> estimate = estimate_multipliers(z);
      if (!estimate.empty()) {
        const double dual_ls = ls_.projected_gradient(estimate);
        if (dual_ls < dual_) lambda_ = std::move(estimate), dual_ = dual_ls;
      }
    }
    if (!options_.quiet)
      std::fprintf(stderr, "  sqp %4d  objective % .8e  violation %.2e  dual %.2e  step %.1e  delta %.1e\n",
                   it_, f0, v_, dual_, alpha_, delta_);
    if (v_ <= cfg_.constraint_tol && dual_ <= cfg_.dual_tol) {
      result_.status = SolveStatus::optimal;
      last_ = "converged";
      return true;
    }
    return false;
  }

  // The QP at z, convexified by the smallest shift found from a third of the last one. Where Ceres
  // cannot solve it (its normal equations fail to factor: the QP's penalty squares the
  // conditioning of the rows), a larger shift regularises it. On success ls_ is at the QP's
  // solution and delta_ the shift; false (status failed, ls_ back at z) when none is solved.
  bool solve_qp(const std::vector<double>& z, const std::vector<double>& c, CeresLeastSquares::Inner& qp) {
    const std::vector<char> pinned = pinned_entries(z);
    double shift = delta_ > 0 ? std::max(1e-20, delta_ / 3) : 0;
    bool built = false;
    for (int attempt = 0; attempt < 12; ++attempt) {
      CeresLeastSquares::Model model;
      while (!(built = builder_.build(z, c, lambda_, cfg_.qp_penalty, shift, model, result_, &lambda_,
                                      &pinned)) &&
             !builder_.evaluation_failed() && shift < 1e10)
        shift = shift == 0 ? 1e-4 : 8 * shift;
      if (!built) break;
      ls_.set_model(std::move(model));
      qp = ls_.solve(cfg_.max_inner, 1e-12);
      inner_ += std::max(1, qp.iterations);
      if (qp.usable) break;
      ls_.set_state(z);
      shift = shift == 0 ? 1e-4 : 8 * shift;
    }
    if (!built || !qp.usable) {
      ls_.set_state(z);
      result_.status = SolveStatus::failed;
      last_ = built ? "QP not solved: " + qp.message
              : builder_.evaluation_failed()
                  ? "the Hessian or Jacobian cannot be evaluated at the current point"
                  : "no positive definite model of the Lagrangian's Hessian";
      return false;
    }
    delta_ = shift;
    return true;
  }

  // The entries of z on a bound that the Lagrangian's gradient pushes against (ModelBuilder::build
  // gives them a unit diagonal).
  std::vector<char> pinned_entries(const std::vector<double>& z) {
    std::vector<char> pinned(nz_, 0);
    const std::vector<double> gl = ls_.lagrangian_gradient(lambda_);
    for (int k = 0; k < nz_; ++k)
      pinned[k] = lo_[k] < hi_[k] && ((z[k] <= lo_[k] && gl[k] > 0) || (z[k] >= hi_[k] && gl[k] < 0));
    return pinned;
  }

  // The filter line search along d from z (gd = grad f^T d): into zt the first acceptable trial
  // point, with alpha_ its step and f_step whether it was accepted as an objective step; false
  // when none is found (the step has become negligible or 40 halvings failed).
  bool line_search(const std::vector<double>& z, const Eigen::VectorXd& d, double gd, double theta0,
                   double f0, std::vector<double>& zt, bool& f_step) {
    double th_t = INFINITY, f_t = INFINITY;
    alpha_ = 1;
    for (int tries = 0; tries < 40; ++tries, alpha_ *= 0.5) {
      for (int k = 0; k < nz_; ++k) zt[k] = z[k] + alpha_ * d[k];
      measure(zt, th_t, f_t);
      // Comparisons allow for rounding, 10 machine epsilons of f (Waechter & Biegler, 3.9):
      // otherwise, at a nearly optimal point, f's last bits refuse the steps that reduce the
      // dual residual.
      const double noise = 10 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(f0));
      auto acceptable = [&](double th, double f, double a) {
        if (!(th <= theta_max_) || in_filter(th, f)) return false;
        // Switching condition: a descent step for f on a nearly feasible point (theta0 <=
        // theta_min) is an f-step.
        f_step = theta0 <= theta_min_ && gd < 0 && a * std::pow(-gd, 2.3) > std::pow(theta0, 1.1);
        if (f_step) return f <= f0 + kEta * a * gd + noise;
        return th <= (1 - kGammaTheta) * theta0 || f <= f0 - kGammaF * theta0 + noise;
      };
      if (acceptable(th_t, f_t, alpha_)) return true;
      if (tries == 0 && std::isfinite(th_t) && th_t >= theta0) {
        const std::vector<double> dz = builder_.correction(ls_.residual());
        if (!dz.empty()) {
          std::vector<double> zs = zt;
          for (int k = 0; k < nz_; ++k) zs[k] += dz[k];
          double th_s, f_s;
          measure(zs, th_s, f_s);
          if (acceptable(th_s, f_s, 1.0)) {
            zt = ls_.state();
            return true;
          }
        }
      }
      if (alpha_ * d.lpNorm<Eigen::Infinity>() <
          1e-14 * (1 + Eigen::Map<const Eigen::VectorXd>(z.data(), nz_).lpNorm<Eigen::Infinity>()))
        return false;
    }
    return false;
  }

  // Restoration, when the line search failed at z: least-squares feasibility within the bounds
  // from z. true to go on from the restored point (with fresh multipliers); false (status failed)
  // when it did not reduce the violation, or after too many restorations.
  bool restoration(const std::vector<double>& z, double theta0, double f0) {
    ls_.set_state(z);
    std::vector<double> zr;
    const bool restored = restore(zr);
    ++restorations_;
    double th_r, f_r;
    measure(zr, th_r, f_r);
    if (!restored || !(th_r < theta0)) {
      ls_.set_state(z);
      result_.status = SolveStatus::failed;
      last_ = "the line search failed and the restoration phase did not reduce the violation";
      return false;
    }
    filter_.emplace_back((1 - kGammaTheta) * theta0, f0 - kGammaF * theta0);
    alpha_ = 0;
    last_ = "restoration";
    if (!options_.quiet)
      std::fprintf(stderr, "  sqp %4d  restoration: violation %.2e -> %.2e\n", it_, theta0, th_r);
    if (std::vector<double> estimate = estimate_multipliers(ls_.state()); !estimate.empty())
      lambda_ = std::move(estimate);
    // Restorations that keep returning to the same (nearly optimal, nearly feasible) point
    // are a cycle, not progress: stop at the restored point (with its multipliers) and say so.
    if (restorations_ > 20) {
      stop_cycling();
      return false;
    }
    return true;
  }

  void stop_cycling() {
    v_ = inf_norm(ls_.residual());
    dual_ = ls_.projected_gradient(lambda_);
    result_.status = SolveStatus::failed;
    char why[200];
    std::snprintf(why, sizeof why,
                  "stopped after %d restorations (the line search kept failing; the last restored point is "
                  "feasible to %.1e, dual residual %.2e)",
                  restorations_, v_, dual_);
    last_ = why;
  }

  // Least-squares feasibility within the bounds from the current point, into zr (variables and
  // slacks where Ceres leaves them); false if Ceres returned nothing usable.
  bool restore(std::vector<double>& zr) {
    CeresLeastSquares feas(nlp_, ls_.x(), LsObjective::none);
    feas.rho = 1.0;
    const auto r = feas.solve(cfg_.max_inner, 1e-14);
    inner_ += r.iterations;
    restoration_evaluations_ += feas.evaluations();
    restoration_seconds_ += feas.eval_seconds();
    result_.derivative_seconds += feas.derivative_seconds();
    zr = feas.state();
    return r.usable;
  }

  // v_ and dual_ of the returned point, and on stderr the entry where the dual residual is largest.
  void report_largest_dual() {
    int worst = -1;
    dual_ = ls_.projected_gradient(lambda_, &worst);
    v_ = inf_norm(ls_.residual());
    const int nvar = nlp_.num_variables();
    const std::vector<double> zz = ls_.state();
    if (worst >= 0 && !options_.quiet)
      std::fprintf(stderr, "  sqp: dual residual largest at %s (%g in [%g, %g])\n",
                   worst < nvar ? nlp_.variable_name(worst).c_str()
                                : ("slack of row " + std::to_string(worst - nvar)).c_str(),
                   zz[worst], lo_[worst], hi_[worst]);
  }

  // The least-squares multipliers at zz (min |grad f + C^T lambda| over the free variables),
  // safeguarded; empty if they cannot be computed.
  std::vector<double> estimate_multipliers(const std::vector<double>& zz) {
    std::vector<double> e = builder_.least_squares_multipliers(zz, lo_, hi_, result_);
    for (double& v : e) v = std::clamp(v, -1e12, 1e12);
    return e;
  }

  static double theta_of(const std::vector<double>& c) {
    double t = 0;
    for (double cj : c) t += std::abs(cj);
    return t;
  }

  // (theta, f) at zz; theta infinite where the NLP cannot be evaluated.
  void measure(const std::vector<double>& zz, double& th, double& f) {
    ls_.set_state(zz);
    f = ls_.objective();
    th = std::isfinite(f) ? theta_of(ls_.residual()) : INFINITY;
    if (!std::isfinite(th)) f = INFINITY;
  }

  bool in_filter(double th, double f) const {
    for (const auto& [ft, ff] : filter_)
      if (th >= ft && f >= ff) return true;
    return false;
  }

  Nlp& nlp_;
  const SolverOptions& options_;
  const Config& cfg_;
  NlpResult& result_;
  const int m_;
  CeresLeastSquares ls_;
  ModelBuilder builder_;
  const int nz_;
  std::vector<double> lo_, hi_;  // the bounds of z, fixed for the solve
  std::vector<double> lambda_;
  std::vector<std::pair<double, double>> filter_;  // (theta, f) corners
  int inner_ = 0, restoration_evaluations_ = 0;    // Ceres iterations of the QPs and restorations
  double restoration_seconds_ = 0;
  double theta_max_ = INFINITY, theta_min_ = 0, delta_ = 0;
  std::string last_ = "no iteration";
  double v_ = INFINITY, dual_ = INFINITY, alpha_ = 0;
  int it_ = 0, restorations_ = 0;
};

NlpResult solve_sqp(Nlp& nlp, const std::vector<double>& x0, const SolverOptions& options, const Config& cfg,
                    const std::vector<double>* lambda0) {
  NlpResult result;
  const auto start = Clock::now();
  InterruptScope interrupt;
  Sqp sqp(nlp, x0, options, cfg, result, lambda0);
  sqp.run();
  sqp.finish(start);
  return result;
}

// method=al, the outer loop of the comment at the top: subproblems to a tolerance omega, then the
// multiplier and penalty updates.
class AugmentedLagrangian {
 public:
  AugmentedLagrangian(Nlp& nlp, const std::vector<double>& x0, const SolverOptions& options,
                      const Config& cfg, NlpResult& result, const std::vector<double>* lambda0)
      : nlp_(nlp),
        options_(options),
        cfg_(cfg),
        result_(result),
        m_(nlp.num_constraints()),
        ls_(nlp, x0, cfg.model ? LsObjective::model : LsObjective::shifted_sqrt),
        builder_(nlp, ls_.slack_index(), static_cast<int>(ls_.state().size())) {
    ls_.rho = cfg.penalty0;
    ls_.lambda.assign(m_, 0.0);
    if (lambda0 && static_cast<int>(lambda0->size()) == m_) {
      for (int j = 0; j < m_; ++j) ls_.lambda[j] = std::clamp((*lambda0)[j], -1e12, 1e12);
    } else {
      std::vector<double> lo(ls_.state().size()), hi(lo.size());
      ls_.bounds(lo, hi);
      const std::vector<double> estimate = builder_.least_squares_multipliers(ls_.state(), lo, hi, result_);
      for (size_t j = 0; j < estimate.size(); ++j) ls_.lambda[j] = std::clamp(estimate[j], -1e12, 1e12);
    }
    v_prev_ = inf_norm(ls_.residual());
    v_ = v_prev_;
  }

  // Outer iterations until optimal, stopped or max_outer; result.status says which.
  void run() {
    result_.status = SolveStatus::iteration_limit;
    for (; outer_ < cfg_.max_outer; ++outer_)
      if (!outer_iteration()) break;
  }

  // The returned point, its numbers and the message into result (start: when the solve began).
  void finish(Clock::time_point start) {
    result_.x = ls_.x();
    result_.lambda = ls_.lambda;
    result_.objective = nlp_.objective(result_.x.data());
    result_.max_violation = max_violation(nlp_, result_.x);
    result_.function_evaluations = ls_.evaluations();
    result_.eval_seconds += ls_.eval_seconds();
    result_.derivative_seconds += ls_.derivative_seconds();
    result_.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    char buf[200];
    std::snprintf(buf, sizeof buf, "%d outer iterations, max |c| %.2e, dual %.2e, rho %.0e (%s)", outer_, v_,
                  dual_, ls_.rho, ls_.linear_solver().c_str());
    result_.message = std::string("Ceres augmented Lagrangian (") + (cfg_.model ? "model" : "sqrt") +
                      " objective) " + outcome(result_.status) + ", " + buf + "; last subproblem: " + last_;
  }

 private:
  // One subproblem and the updates after it; false when the solve stops (result.status says why).
  bool outer_iteration() {
    const double f = ls_.objective();
    if (!std::isfinite(f)) {
      result_.status = SolveStatus::failed;
      last_ = "the NLP cannot be evaluated at the current point";
      return false;
    }
    // Inexact early subproblems, tighter as the multipliers settle.
    const double omega = std::max(0.1 * cfg_.dual_tol, std::pow(0.1, solved_ + 1));
    int used = 0;
    bool failed = false;
    if (!cfg_.model) {
      ls_.f_low = f - std::max(1.0, std::abs(f));
      const auto inner = ls_.solve(cfg_.max_inner, omega);
      used = inner.iterations;
      last_ = inner.message;
      failed = !inner.usable;
    } else {
      failed = !newton_subproblem(omega, used);
    }
    result_.iterations += used;
    if (failed) {
      result_.status = SolveStatus::failed;
      return false;
    }
    if (interrupt_requested()) {
      result_.status = SolveStatus::interrupted;
      last_ = "interrupted";
      return false;
    }
    return !update(omega, used);
  }

  // After a subproblem (omega its tolerance, used its Ceres iterations): the violation, the dual
  // residual, the multiplier and penalty updates; true, and status optimal, when converged.
  bool update(double omega, int used) {
    const std::vector<double> c = ls_.residual();
    v_ = inf_norm(c);
    std::vector<double> mu(m_);
    for (int j = 0; j < m_; ++j) mu[j] = ls_.lambda[j] + ls_.rho * c[j];
    dual_ = ls_.projected_gradient(mu);
    if (!options_.quiet)
      std::fprintf(stderr, "  outer %2d  inner %4d  objective % .8e  violation %.2e  dual %.2e  rho %.1e\n",
                   outer_, used, ls_.objective(), v_, dual_, ls_.rho);
    const bool optimal = v_ <= cfg_.constraint_tol && dual_ <= cfg_.dual_tol;
    // Model mode: a subproblem left unfinished (inner budget spent) is continued by the next
    // outer iteration with the same lambda and rho; judging the penalty by an unfinished
    // subproblem's violation only inflates rho and the conditioning. The sqrt mode rarely
    // finishes a subproblem and updates every time.
    if (optimal || !cfg_.model || dual_ <= 10 * omega) {
      for (int j = 0; j < m_; ++j) ls_.lambda[j] = std::clamp(mu[j], -1e12, 1e12);
      if (v_ > 0.25 * v_prev_ && v_ > cfg_.constraint_tol) ls_.rho = std::min(10 * ls_.rho, 1e12);
      v_prev_ = v_;
      ++solved_;
    }
    if (optimal) {
      result_.status = SolveStatus::optimal;
      ++outer_;
    }
    return optimal;
  }

  // Minimise the augmented Lagrangian by trust-region Newton steps: each step is one Ceres
  // solve of its quadratic model (objective model with the Lagrangian's curvature, rows
  // linearised), accepted when the true augmented Lagrangian falls by a fair share of the
  // model's prediction; delta (a Levenberg-Marquardt weight on |d|^2) adapts to that ratio.
  // used: the Ceres iterations spent; false when no model could be built (last_ says why).
  bool newton_subproblem(double omega, int& used) {
    int steps = 0;
    while (used < cfg_.max_inner && steps < cfg_.max_inner && !interrupt_requested()) {
      const std::vector<double> c = ls_.residual(), mu = multipliers();
      if (ls_.projected_gradient(mu) <= omega) break;
      CeresLeastSquares::Model model;
      double shift = delta_;
      if (!build_model(c, shift, model)) return false;
      ++steps;
      if (!newton_step(std::move(model), shift, omega, used)) break;
    }
    return true;
  }

  // The model at the current point (c its residual) with the smallest weight shift, from delta_ up
  // by factors of 10, that makes it positive definite; false (last_ says why) if none does.
  bool build_model(const std::vector<double>& c, double& shift, CeresLeastSquares::Model& model) {
    bool built = false;
    while (!(built = builder_.build(ls_.state(), c, ls_.lambda, ls_.rho, shift, model, result_)) &&
           !builder_.evaluation_failed() && shift < 1e8)
      shift *= 10;
    if (!built)
      last_ = builder_.evaluation_failed()
                  ? "the Hessian or Jacobian cannot be evaluated at the current point"
                  : "no positive definite model of the augmented Lagrangian's Hessian";
    return built;
  }

  // One step on model (built with weight shift): kept or rejected by the ratio of actual to
  // predicted decrease, which sets the next delta_. false when the model sees no further decrease
  // (the subproblem is done).
  bool newton_step(CeresLeastSquares::Model&& model, double shift, double omega, int& used) {
    const std::vector<double> z0 = ls_.state();
    const double phi0 = ls_.objective() + ls_.penalty();
    ls_.set_model(std::move(model));
    const double m0 = ls_.model_cost();
    const auto inner = ls_.solve(std::max(1, cfg_.max_inner - used), 1e-3 * omega);
    used += std::max(1, inner.iterations);
    last_ = inner.message;
    const double pred = m0 - ls_.model_cost();
    const double phi1 = ls_.objective() + ls_.penalty();
    if (!inner.usable || !(pred > 1e-16 * (1 + std::abs(phi0)))) {
      ls_.set_state(z0);
      if (inner.usable) return false;  // the model sees no further decrease
      delta_ = 4 * shift;
      return true;
    }
    double ratio = std::isfinite(phi1) ? (phi0 - phi1) / pred : -1;
    if (ratio < 0.75) ratio = corrected_ratio(ratio, phi0, pred);
    // The weight actually used is shift (>= delta when positive definiteness needed more).
    if (ratio < 0.01) ls_.set_state(z0);  // rejected
    if (ratio > 0.75)
      delta_ = std::max(1e-10, shift / 3);
    else if (ratio < 0.25)
      delta_ = std::min(1e20, shift * 4);
    else
      delta_ = shift;
    return true;
  }

  // Tries the second-order correction of the trial point and keeps it if it does better: the
  // ratio of the point ls_ is left at (ratio: the trial point's; phi0, pred: of the step).
  double corrected_ratio(double ratio, double phi0, double pred) {
    const std::vector<double> z1 = ls_.state(), lin = ls_.linearised_residual();
    std::vector<double> second = ls_.residual();  // c(z1) minus its linearisation
    for (int j = 0; j < m_; ++j) second[j] -= lin[j];
    const std::vector<double> dz = builder_.correction(second);
    if (dz.empty()) return ratio;
    std::vector<double> z2 = z1;
    for (size_t k = 0; k < z2.size(); ++k) z2[k] += dz[k];
    ls_.set_state(z2);
    const double phi2 = ls_.objective() + ls_.penalty();
    const double ratio2 = std::isfinite(phi2) ? (phi0 - phi2) / pred : -1;
    if (ratio2 > ratio) return ratio2;
    ls_.set_state(z1);
    return ratio;
  }

  // The first-order multiplier estimate lambda + rho c at the current point.
  std::vector<double> multipliers() {
    const std::vector<double> c = ls_.residual();
    std::vector<double> mu(m_);
    for (int j = 0; j < m_; ++j) mu[j] = ls_.lambda[j] + ls_.rho * c[j];
    return mu;
  }

  Nlp& nlp_;
  const SolverOptions& options_;
  const Config& cfg_;
  NlpResult& result_;
  const int m_;
  CeresLeastSquares ls_;
  ModelBuilder builder_;
  double v_prev_ = 0, v_ = 0, dual_ = INFINITY;
  double delta_ = 1e-4;  // model mode: the Levenberg-Marquardt weight on |d|^2, adapted by the step ratio
  std::string last_;
  int outer_ = 0, solved_ = 0;  // solved: subproblems finished (to omega)
};

NlpResult solve_al(Nlp& nlp, const std::vector<double>& x0, const SolverOptions& options, const Config& cfg,
                   const std::vector<double>* lambda0) {
  NlpResult result;
  const auto start = Clock::now();
  InterruptScope interrupt;
  AugmentedLagrangian al(nlp, x0, options, cfg, result, lambda0);
  al.run();
  al.finish(start);
  return result;
}

}  // namespace

void CeresSolver::check_options(const SolverOptions& options) const { parse(options); }

NlpResult CeresSolver::solve(Nlp& nlp, const std::vector<double>& x0, const SolverOptions& options) {
  const Config cfg = parse(options);
  NlpResult result =
      cfg.sqp ? solve_sqp(nlp, x0, options, cfg, nullptr) : solve_al(nlp, x0, options, cfg, nullptr);
  result.options_in_force = options_in_force(cfg);
  return result;
}

// method=al keeps its least-squares estimate: started from a coarser mesh's carried multipliers
// it took more iterations than from it (docs/warm-starts.md).
NlpResult CeresSolver::solve_warm(Nlp& nlp, const NlpStart& start, const SolverOptions& options) {
  const Config cfg = parse(options);
  NlpResult result = cfg.sqp ? solve_sqp(nlp, start.x, options, cfg, &start.lambda)
                             : solve_al(nlp, start.x, options, cfg, nullptr);
  result.options_in_force = options_in_force(cfg);
  return result;
}

std::string CeresSolver::version() const { return CERES_VERSION_STRING; }

LOBATTO_REGISTER_SOLVER(
    "ceres",
    "SQP with a filter line search (method=sqp, default) or augmented Lagrangian (method=al), "
    "subproblems solved by Ceres least squares",
    [] { return std::make_unique<CeresSolver>(); });

}  // namespace lobatto
