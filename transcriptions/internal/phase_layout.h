// Where one phase's variables and constraint rows sit in a collocation NLP, and how a segment
// numbers its own variables. Internal to transcriptions/ (CollocationNlp).
//
// Points k = 0..points-1 run through the phase, segment s owning points first_point(s) ..
// first_point(s) + P - 1 (adjacent segments share their end point). Each segment has its own
// scheme (one for the whole phase, or one per segment's degree with Radau), so its sizes are in
// its SegmentShape. A point that is a node of its segment's scheme has state variables; every
// point has control variables; then the phase's t0, tf. A segment's local variables v are [the
// nodes' states, the points' controls, t0, tf, p].
#pragma once

#include <vector>

#include "framework/phase.h"
#include "transcriptions/collocation_scheme.h"

namespace lobatto::collocation {

// One segment's scheme, its sizes and where its points, defects and collocation points start.
struct SegmentShape {
  const CollocationScheme* scheme = nullptr;
  // Points, nodes, collocation points and defects (of nx rows each), and local variables.
  int P = 0, nn = 0, nc = 0, ndef = 0, nv = 0;
  int first_point = 0, first_defect = 0, first_collocation = 0;  // in the phase's numbering
  int nx = 0, nu = 0, np = 0, m = 0;                             // the phase's

  int local_state(int node, int r) const { return node * nx + r; }
  int local_control(int point, int r) const { return nn * nx + point * nu + r; }
  int local_t0() const { return nn * nx + P * nu; }
  int local_tf() const { return local_t0() + 1; }
  int local_parameter(int q) const { return local_t0() + 2 + q; }
};

struct PhaseLayout {
  // Sizes: states, controls, parameters and the width of a point's z = [x, u, p, t].
  int nx = 0, nu = 0, np = 0, m = 0;
  // Segments, points of the phase, defects (state vectors) and collocation points of all segments.
  int S = 0, npts = 0, ndefects = 0, ncollocation = 0;
  int npath = 0;                         // path constraints (rows per point)
  int nint = 0;                          // integral constraints (rows of the whole phase)
  std::vector<SegmentShape> segment;     // per segment
  std::vector<int> collocation_segment;  // per collocation point of the phase: its segment
  std::vector<double> tau;               // per point: fraction of the phase
  std::vector<double> seg_len;           // per segment: fraction of the phase
  std::vector<int> xvar, uvar;           // per point: first state / control variable (-1: none)
  int t0v = -1, tfv = -1;                // the phase's initial and final time variables
  std::vector<int> param_var;            // the problem's parameters (variables after every phase)
  int defect_row0 = 0, path_row0 = 0, integral_row0 = 0;
  std::vector<std::vector<int>> seg_vars;  // [s][local] -> global
  // Per node point with path constraints: the variables of its [X, U, t0, tf, p].
  std::vector<std::vector<int>> point_vars;

  // Numbers the phase's variables from first_variable on (the parameters' are set later, by
  // set_parameters, once every phase has its variables): with one scheme for every segment, or
  // with segment s's scheme schemes[s].
  PhaseLayout(const Phase& phase, const CollocationScheme& scheme, int np, int first_variable);
  PhaseLayout(const Phase& phase, const std::vector<const CollocationScheme*>& schemes, int np,
              int first_variable);
  int num_variables() const { return tfv + 1 - first_variable_; }
  void set_parameters(const std::vector<int>& variables);

  const SegmentShape& shape(int s) const { return segment[s]; }
  const CollocationScheme& scheme(int s) const { return *segment[s].scheme; }
  int first_point(int s) const { return segment[s].first_point; }
  int point(int s, int j) const { return segment[s].first_point + j; }
  bool has_states(int k) const { return xvar[k] >= 0; }
  int state_variable(int k, int r) const { return xvar[k] + r; }
  int control_variable(int k, int r) const { return uvar[k] + r; }
  int defect_row(int s, int defect, int r) const {
    return defect_row0 + (segment[s].first_defect + defect) * nx + r;
  }
  int path_row(int k, int i) const { return path_row0 + k * npath + i; }
  int integral_row(int i) const { return integral_row0 + i; }
  double time_at(int k, double t0, double tf) const { return t0 + tau[k] * (tf - t0); }

 private:
  int first_variable_ = 0;
};

}  // namespace lobatto::collocation
