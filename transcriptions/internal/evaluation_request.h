// What one pass of a collocation NLP computes and where it writes it: the one argument of every
// evaluation function of CollocationNlp. Internal to transcriptions/.
#pragma once

namespace lobatto::collocation {

enum class Order {
  values,  // objective and constraint values
  first,   // + the constraints' Jacobian and the objective's gradient
  second,  // the Hessian of the Lagrangian sigma f + lambda^T g
};

struct EvaluationRequest {
  const double* x = nullptr;  // the point
  Order order = Order::values;
  double* constraints = nullptr;         // g (written), or null
  double* objective = nullptr;           // f (added to), or null
  double* objective_gradient = nullptr;  // first order: added to, or null
  double* jacobian = nullptr;            // first order: the entries' values, or null
  double sigma = 0;                      // second order: the objective's factor
  const double* lambda = nullptr;        // second order: the constraints' multipliers
  double* hessian = nullptr;             // second order: the lower triangle's values
  // A scaled pass (scaled_jacobian, scaled_hessian): the factors of the constraint rows and of
  // the variables, applied to each dense block as it is written; null otherwise.
  const double* row_scale = nullptr;
  const double* col_scale = nullptr;

  int level() const { return static_cast<int>(order); }
};

}  // namespace lobatto::collocation
