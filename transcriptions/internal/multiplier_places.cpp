#include "transcriptions/internal/multiplier_places.h"

namespace lobatto::collocation {

namespace {

// Radau's defect j at its Radau point j + 1; the others' at their collocation points (the
// trapezoid's at the segment's middle), as the costate estimates place them.
double defect_tau(const PhaseLayout& L, int s, int jd) {
  const CollocationScheme& sc = L.scheme(s);
  if (!sc.collocates_start) return L.tau[L.point(s, jd + 1)];
  if (jd < static_cast<int>(sc.colloc.size())) return L.tau[L.point(s, sc.colloc[jd])];
  return 0.5 * (L.tau[L.first_point(s)] + L.tau[L.point(s, sc.points() - 1)]);
}

// A variable of the first or last point: a family of its own at its end.
MultiplierPlace end_place(const std::string& phase, const std::string& what, int k) {
  return {phase, what + (k == 0 ? " (initial)" : " (final)"), k == 0 ? 0.0 : 1.0, true};
}

// Each point's quadrature weight as a fraction of the phase: its segments' weights for it, times
// their lengths (a point between two segments has a share of each).
std::vector<double> point_quadrature(const PhaseLayout& L) {
  std::vector<double> w(L.npts, 0.0);
  for (int s = 0; s < L.S; ++s)
    for (int j = 0; j < L.scheme(s).points(); ++j)
      w[L.point(s, j)] += L.seg_len[s] * L.scheme(s).quadrature[j];
  return w;
}

}  // namespace

void place_phase_rows_and_variables(const Phase& ph, const PhaseLayout& L, std::vector<MultiplierPlace>& rows,
                                    std::vector<MultiplierPlace>& variables) {
  const std::string& name = ph.name();
  const std::vector<double> weight = point_quadrature(L);
  for (int s = 0; s < L.S; ++s)
    for (int jd = 0; jd < L.shape(s).ndef; ++jd)
      for (int r = 0; r < L.nx; ++r)
        rows[L.defect_row(s, jd, r)] = {name, "defect " + ph.state_specs()[r].name, defect_tau(L, s, jd),
                                        true};
  for (int k = 0; k < L.npts; ++k)
    for (int i = 0; i < L.npath; ++i)
      rows[L.path_row(k, i)] = {name, "path " + std::to_string(i), L.tau[k], false, weight[k]};
  const int last = L.npts - 1;
  for (int k = 0; k < L.npts; ++k) {
    const bool end = k == 0 || k == last;
    for (int r = 0; L.has_states(k) && r < L.nx; ++r) {
      const std::string what = "state " + ph.state_specs()[r].name;
      variables[L.state_variable(k, r)] =
          end ? end_place(name, what, k) : MultiplierPlace{name, what, L.tau[k], false, weight[k]};
    }
    for (int r = 0; r < L.nu; ++r) {
      const std::string what = "control " + ph.control_specs()[r].name;
      variables[L.control_variable(k, r)] =
          end ? end_place(name, what, k) : MultiplierPlace{name, what, L.tau[k], false, weight[k]};
    }
  }
}

}  // namespace lobatto::collocation
