// Ceres Solver least squares on an Nlp's constraints: the feasibility presolve
// (--presolve ceres-feasibility) and the machinery the ceres back end (solvers/ceres_solver.cpp)
// builds its augmented-Lagrangian subproblems with.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "framework/nlp.h"

namespace lobatto {

// Minimises the squared constraint violation, sum_j (g_j(x) - s_j)^2 over every row (defects,
// boundary conditions, linkage, path constraints), within the variable bounds, from x0: rows
// with g_l < g_u get a slack s_j in [g_l, g_u], equality rows have s_j = g_l. Levenberg-Marquardt
// with the exact sparse Jacobian; the objective is ignored. Returns the new point, or x0 when
// the violation did not fall. *before and *after (if given) receive max_violation(nlp, .) at
// x0 and at the returned point; a line on stderr reports them unless quiet.
std::vector<double> ceres_feasibility(Nlp& nlp, const std::vector<double>& x0, bool quiet, double* before,
                                      double* after);

// The least-squares form of  F(x) + lambda^T c + (rho/2) |c|^2  = F(x) + (rho/2) |c + lambda/rho|^2 + const,
// c = g(x) - t, t_j = s_j for a ranged row (slack bounded by g_l, g_u), t_j = g_l for an
// equality row; variables bounded by the NLP's bounds (fixed ones held constant). Residuals:
// r_j = sqrt(rho) (c_j + lambda_j/rho) per row, and for the objective term F either
//   none:          F = 0 (the feasibility presolve);
//   shifted_sqrt:  F = f - f_low, one residual r_0 = sqrt(2 (f - f_low)), Jacobian grad f / r_0;
//   model:         F = g^T d + 1/2 |R d|^2, d = x - center, a quadratic model given by set_model,
//                  as the n residuals R d + w with R^T w = g; the rows are then linearised.
// Ceres minimises half the sum of squares, which is the expression above. One parameter block
// per variable and per slack, one residual block per row over the variables of that row, so
// Ceres sees the NLP's sparsity; the NLP is evaluated once per Ceres evaluation (an
// EvaluationCallback) and the cost functions read the cache.
class CeresLeastSquares {
 public:
  enum class Objective { none, shifted_sqrt, model };
  CeresLeastSquares(Nlp& nlp, const std::vector<double>& x0, Objective objective);
  ~CeresLeastSquares();
  CeresLeastSquares(const CeresLeastSquares&) = delete;
  CeresLeastSquares& operator=(const CeresLeastSquares&) = delete;

  // Weights of the next solve().
  double rho = 1.0;
  std::vector<double> lambda;  // one per row, zeros
  double f_low = 0.0;          // shifted_sqrt: the objective residual needs f > f_low

  // Objective::model: the objective term is  g^T d + 1/2 |R d|^2  over z = (variables, slacks),
  // d = z - center, entered as the residuals R d + w with R^T w = g (R by triplets, one row per
  // entry of z); and the rows are linearised at the centre, r_j = sqrt(rho_m) (c_j + J_j d +
  // lambda_m,j / rho_m), with the model's own rho_m and lambda_m. One solve() is then the
  // bound-constrained minimisation of that quadratic. set_model moves the point to the centre.
  struct Model {
    std::vector<double> center;  // z
    std::vector<int> rows, cols;
    std::vector<double> values;
    std::vector<double> offset;  // w
    double rho = 1;
    std::vector<double> lambda;
  };
  void set_model(Model model);
  double model_cost() const;  // half the sum of squares of the model problem at the current z
  std::vector<double> linearised_residual() const;  // c0 + C (z - center), model mode
  std::vector<int> slack_index() const;             // per row: its slack's index in z, or -1

  struct Inner {
    int iterations = 0;
    bool usable = false;  // Ceres returned a point (converged or not)
    bool converged = false;
    std::string message;
  };
  // Levenberg-Marquardt from the current point: stops on the projected-gradient tolerance,
  // max_iterations, or Ceres's own function/parameter tolerances.
  Inner solve(int max_iterations, double gradient_tolerance);

  std::vector<double> x() const;                 // current variables (the slacks stay inside)
  std::vector<double> state() const;             // variables and slacks
  void set_state(const std::vector<double>& z);  // clamped to the bounds
  void bounds(std::vector<double>& lower, std::vector<double>& upper) const;  // of state()
  double objective();                                                         // f at the current point
  std::vector<double> residual();  // c = g - t at the current point
  double penalty();                // lambda^T c + (rho/2) |c|^2 at the current point
  // The gradient of f + mu^T c over variables and slacks at the current point.
  std::vector<double> lagrangian_gradient(const std::vector<double>& mu);
  // Largest component of the projected gradient of f + mu^T c over variables and slacks;
  // *worst (if given): the index in state() where it is largest.
  double projected_gradient(const std::vector<double>& mu, int* worst = nullptr);

  std::string linear_solver() const;
  double eval_seconds() const;
  double derivative_seconds() const;
  int evaluations() const;  // constraint evaluations

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lobatto
