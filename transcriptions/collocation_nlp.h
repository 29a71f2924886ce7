// Turns a Problem into a sparse NLP with any local collocation scheme (see
// collocation_scheme.h), and an NLP point back into a Trajectory.
//
// Derivatives: dynamics, path constraints and integrands are differentiated per point (inputs
// z = [x, u, p, t], so the AD width is nx + nu + np + 1); the transcription chains those
// per-point first and second derivatives through its fixed coefficients, including the
// interpolated collocation states, which depend on the node values f(x_i, u_i, t_i).
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "framework/problem.h"
#include "transcriptions/collocation_scheme.h"
#include "transcriptions/transcription.h"

namespace lobatto {

class CollocationNlp : public TranscribedNlp {
 public:
  CollocationNlp(const Problem& problem, CollocationScheme scheme);
  ~CollocationNlp() override;

  double objective(const double* x) override;
  void objective_gradient(const double* x, double* grad) override;
  void constraints(const double* x, double* g) override;
  void jacobian(const double* x, double* values) override;
  void hessian(const double* x, double sigma, const double* lambda, double* values) override;
  // Scaled as they are formed: each segment's dense blocks before they are written.
  bool scaled_jacobian(const double* x, const double* row_scale, const double* col_scale,
                       double* values) override;
  bool scaled_hessian(const double* x, double sigma, const double* lambda, const double* col_scale,
                      double* values) override;
  void expect_hessian_with_jacobian(bool yes) override { hessian_with_jacobian_ = yes; }
  std::string variable_name(int i) const override { return var_names_[i]; }
  std::string constraint_name(int j) const override { return con_names_[j]; }

  const Problem& problem() const { return problem_; }
  const CollocationScheme& scheme() const { return scheme_; }
  std::vector<double> initial_point() const override { return x0_; }
  // Replaces the initial point by a trajectory sampled onto this mesh.
  void set_initial_point(const Trajectory& guess) override;
  Trajectory trajectory(const double* x) const override;
  std::vector<int> segments() const override;

 private:
  struct Block;  // one differentiable piece with its variable map and derivative indices
  struct PhaseData;

  void build_phase(int ip);
  void build_endpoint_blocks();
  void finish_structure();
  int jac_index(int row, int col);
  int hess_index(int a, int b);

  // Evaluation core. level 0: values, 1: + Jacobian, 2: + Hessian of the Lagrangian.
  void eval_phase(int ip, const double* x, int level, double* g, double* jac, double* obj_grad, double* obj,
                  double sigma, const double* lambda, double* hess);
  void eval_endpoints(const double* x, int level, double* g, double* jac, double* obj_grad, double* obj,
                      double sigma, const double* lambda, double* hess);

  Problem problem_;
  CollocationScheme scheme_;
  std::vector<PhaseData> phases_;
  std::vector<Block> endpoint_blocks_;  // boundary constraints, linkages, objective
  int objective_block_ = -1;
  std::vector<int> param_var_;
  std::vector<double> x0_;
  std::vector<std::string> var_names_, con_names_;
  bool hessian_with_jacobian_ = false;
  // The factors of the evaluation in progress (scaled_jacobian, scaled_hessian), null otherwise:
  // constraint rows and variables.
  const double* row_scale_ = nullptr;
  const double* col_scale_ = nullptr;
  // The entries zeroed before a pass, as ranges [first, end) of the values: the others (the
  // segments' defect blocks in the Jacobian, their own runs in the Hessian) a segment assigns,
  // first in the pass by the order of evaluation (finish_structure).
  std::vector<std::pair<int, int>> jac_added_, hess_added_;

  // structure construction
  struct PairHash {
    size_t operator()(const std::pair<int, int>& p) const {
      return std::hash<long long>()((static_cast<long long>(p.first) << 32) ^ p.second);
    }
  };
  std::unordered_map<std::pair<int, int>, int, PairHash> jac_map_, hess_map_;
};

}  // namespace lobatto

namespace lobatto {
// A transcription by a local collocation scheme (trapezoid, Hermite-Simpson, Gauss-Lobatto 7).
class LocalCollocation : public Transcription {
 public:
  explicit LocalCollocation(CollocationScheme scheme) : scheme_(std::move(scheme)) {}
  std::unique_ptr<TranscribedNlp> transcribe(const Problem& problem) const override {
    return std::make_unique<CollocationNlp>(problem, scheme_);
  }
  const CollocationScheme& scheme() const { return scheme_; }
  int order() const override { return scheme_.order; }

 private:
  CollocationScheme scheme_;
};
}  // namespace lobatto
