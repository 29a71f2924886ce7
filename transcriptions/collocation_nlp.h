// Turns a Problem into a sparse NLP with any local collocation scheme (see
// collocation_scheme.h), and an NLP point back into a Trajectory.
//
// Derivatives: dynamics, path constraints and integrands are differentiated per point (inputs
// z = [x, u, p, t], so the AD width is nx + nu + np + 1); the transcription chains those
// per-point first and second derivatives through its fixed coefficients, including the
// interpolated collocation states, which depend on the node values f(x_i, u_i, t_i).
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "framework/problem.h"
#include "transcriptions/collocation_scheme.h"
#include "transcriptions/transcription.h"

namespace lobatto {

namespace collocation {
struct EndpointBlock;
struct EvaluationRequest;
struct PointEvals;
struct SegmentWorkspace;
}  // namespace collocation

class CollocationNlp : public TranscribedNlp {
 public:
  // One scheme for every segment.
  CollocationNlp(const Problem& problem, CollocationScheme scheme);
  // A scheme per segment by its degree (Phase::segment_degrees, default_degree where none is given).
  CollocationNlp(const Problem& problem, std::function<CollocationScheme(int)> scheme_of_degree,
                 int default_degree);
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
  // The scheme of every segment; with a scheme per degree, the default degree's.
  const CollocationScheme& scheme() const { return scheme_; }
  std::vector<double> initial_point() const override { return x0_; }
  // Replaces the initial point by a trajectory sampled onto this mesh.
  void set_initial_point(const Trajectory& guess) override;
  Trajectory trajectory(const double* x) const override;
  std::vector<int> segments() const override;
  // Radau phases: the transformed adjoint (docs/transcriptions.md), the costate at a Radau point
  // -lambda of its defects, at the phase's start sum_j D(j, 0) lambda_j; other schemes: none.
  void add_costates(const double* x, const double* lambda, Trajectory& trajectory) const override;
  bool is_defect(int j) const override;
  MultiplierPlace constraint_place(int j) const override { return con_places_[j]; }
  MultiplierPlace variable_place(int i) const override { return var_places_[i]; }

 private:
  struct PhaseData;   // a phase's layout, functions, structure and kept evaluations
  struct Workspaces;  // the buffers of each worker of the parallel sweeps, and of the endpoints

  // Construction: each phase's variables (with bounds, names, initial point and scales), then
  // every phase's rows, the endpoint blocks, and the structure of the derivatives.
  void add_phase(int ip);
  void set_phase_initial_point(int ip);
  // Phase ip from its namesake in a guess (set_initial_point): by state and control names.
  void set_phase_from_guess(int ip, const PhaseTrajectory& guess);
  void set_phase_scale_hints(int ip);
  void add_phase_rows(int ip);
  void add_row_block(collocation::EndpointBlock b, double lower, double upper, double scale_hint = 0.0);
  void add_start_control_blocks();
  void add_boundary_blocks();
  void add_end_point_blocks();
  void add_control_rows();
  void add_link_blocks();
  void add_objective_block();
  void finish_structure();
  void place_rows_and_variables();

  // Evaluation: one pass over every phase, then the endpoint blocks.
  void evaluate(const collocation::EvaluationRequest& request);
  void eval_phase(int ip, const collocation::EvaluationRequest& request);
  void add_integral_rows(PhaseData& pd, const collocation::EvaluationRequest& request);
  void eval_segments(PhaseData& pd, const collocation::PointEvals& evals,
                     const collocation::EvaluationRequest& request, bool chain_known);
  void eval_segment(PhaseData& pd, const collocation::PointEvals& evals,
                    const collocation::EvaluationRequest& request, int s,
                    collocation::SegmentWorkspace& workspace, bool direct, bool chain_known);

  // Throws InputError if a phase's degrees do not fit its mesh or the transcription.
  std::vector<const CollocationScheme*> segment_schemes(const Phase& phase);
  void build();

  Problem problem_;
  CollocationScheme scheme_;
  std::function<CollocationScheme(int)> scheme_of_degree_;  // empty: scheme_ for every segment
  std::map<int, CollocationScheme> schemes_by_degree_;
  std::vector<PhaseData> phases_;
  std::vector<collocation::EndpointBlock> endpoint_blocks_;  // boundary constraints, linkages, objective
  int objective_block_ = -1;
  std::vector<int> param_var_;
  std::vector<double> x0_;
  std::vector<std::string> var_names_, con_names_;
  std::vector<MultiplierPlace> var_places_, con_places_;
  std::vector<int> control_rows_;  // the rows of add_control_rows (of one mesh's own: no tau)
  bool hessian_with_jacobian_ = false;
  // The entries zeroed before a pass, as ranges [first, end) of the values: the others (the
  // segments' defect blocks in the Jacobian, their own runs in the Hessian) a segment assigns,
  // first in the pass by the order of evaluation (finish_structure).
  std::vector<std::pair<int, int>> jac_added_, hess_added_;
  std::unique_ptr<Workspaces> workspaces_;
};

}  // namespace lobatto

namespace lobatto {
// Legendre-Gauss-Radau collocation with a degree per segment (Phase::segment_degrees).
class RadauCollocation : public Transcription {
 public:
  static constexpr int kDefaultDegree = 5;
  explicit RadauCollocation(int default_degree = kDefaultDegree) : default_degree_(default_degree) {}
  std::unique_ptr<TranscribedNlp> transcribe(const Problem& problem) const override {
    return std::make_unique<CollocationNlp>(problem, radau_scheme, default_degree_);
  }
  int default_degree() const override { return default_degree_; }
  int order() const override { return 2 * default_degree_ - 1; }

 private:
  int default_degree_;
};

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
