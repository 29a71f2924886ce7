#include "transcriptions/internal/phase_layout.h"

namespace lobatto::collocation {

PhaseLayout::PhaseLayout(const Phase& phase, const CollocationScheme& scheme, int num_parameters,
                         int first_variable)
    : first_variable_(first_variable) {
  nx = phase.num_states();
  nu = phase.num_controls();
  np = num_parameters;
  m = nx + nu + np + 1;
  S = phase.num_segments();
  P = scheme.points();
  nn = static_cast<int>(scheme.nodes.size());
  nc = static_cast<int>(scheme.colloc.size());
  ndef = scheme.defects();
  npts = S * (P - 1) + 1;
  seg_len = phase.mesh_fractions();
  tau.resize(npts);
  double start = 0;
  for (int s = 0; s < S; ++s) {
    for (int j = 0; j < P; ++j) tau[point(s, j)] = start + seg_len[s] * scheme.s[j];
    start += seg_len[s];
  }
  tau.back() = 1.0;

  // Per point [X if node][U], then t0, tf.
  int next = first_variable;
  xvar.assign(npts, -1);
  uvar.assign(npts, -1);
  for (int k = 0; k < npts; ++k) {
    const int j = k == 0 ? 0 : (k - 1) % (P - 1) + 1;
    if (scheme.is_node[j]) {
      xvar[k] = next;
      next += nx;
    }
    uvar[k] = next;
    next += nu;
  }
  t0v = next;
  tfv = next + 1;

  nv = nn * nx + P * nu + 2 + np;
  seg_vars.assign(S, std::vector<int>(nv));
  for (int s = 0; s < S; ++s) {
    auto& sv = seg_vars[s];
    for (int i = 0; i < nn; ++i) {
      const int k = point(s, scheme.nodes[i]);
      for (int r = 0; r < nx; ++r) sv[local_state(i, r)] = state_variable(k, r);
    }
    for (int j = 0; j < P; ++j)
      for (int r = 0; r < nu; ++r) sv[local_control(j, r)] = control_variable(point(s, j), r);
    sv[local_t0()] = t0v;
    sv[local_tf()] = tfv;
  }
  point_vars.assign(npts, {});
}

void PhaseLayout::set_parameters(const std::vector<int>& variables) {
  param_var = variables;
  for (int s = 0; s < S; ++s)
    for (int q = 0; q < np; ++q) seg_vars[s][local_parameter(q)] = param_var[q];
  for (int k = 0; k < npts; ++k) {
    if (!has_states(k) || npath == 0) continue;
    auto& pv = point_vars[k];
    pv.clear();
    for (int r = 0; r < nx; ++r) pv.push_back(state_variable(k, r));
    for (int r = 0; r < nu; ++r) pv.push_back(control_variable(k, r));
    pv.push_back(t0v);
    pv.push_back(tfv);
    for (int q = 0; q < np; ++q) pv.push_back(param_var[q]);
  }
}

}  // namespace lobatto::collocation
