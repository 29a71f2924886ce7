#include "transcriptions/internal/collocation_structure.h"

#include <algorithm>
#include <unordered_set>

namespace lobatto::collocation {

int SparsityBuilder::jacobian_entry(int row, int col) {
  auto [it, inserted] = jac_map_.try_emplace({row, col}, static_cast<int>(jac_rows_.size()));
  if (inserted) {
    jac_rows_.push_back(row);
    jac_cols_.push_back(col);
  }
  return it->second;
}

int SparsityBuilder::hessian_entry(int a, int b) {
  const int r = std::max(a, b), c = std::min(a, b);
  auto [it, inserted] = hess_map_.try_emplace({r, c}, static_cast<int>(hess_rows_.size()));
  if (inserted) {
    hess_rows_.push_back(r);
    hess_cols_.push_back(c);
  }
  return it->second;
}

namespace {

using Uses = std::vector<std::vector<bool>>;

// [point][local variable]: what point j's z = [x, u, p, t] depends on. A node: its own states and
// controls; a collocation point: the nodes its interpolant reads (their states, and through their
// slopes f their controls) and its own control. Every point: t0, tf and the parameters.
Uses point_dependencies(const SegmentShape& g) {
  const CollocationScheme& sc = *g.scheme;
  Uses deps(g.P, std::vector<bool>(g.nv, false));
  auto add_point = [&](std::vector<bool>& d, int node, int point) {
    if (node >= 0)
      for (int r = 0; r < g.nx; ++r) d[g.local_state(node, r)] = true;
    for (int r = 0; r < g.nu; ++r) d[g.local_control(point, r)] = true;
  };
  for (int i = 0; i < g.nn; ++i) add_point(deps[sc.nodes[i]], i, sc.nodes[i]);
  for (int ci = 0; ci < g.nc; ++ci) {
    auto& d = deps[sc.colloc[ci]];
    add_point(d, -1, sc.colloc[ci]);
    for (int i = 0; i < g.nn; ++i)
      if (sc.A(ci, i) != 0.0 || sc.B(ci, i) != 0.0) add_point(d, i, sc.nodes[i]);
  }
  for (auto& d : deps)
    for (int a = g.local_t0(); a < g.nv; ++a) d[a] = true;
  return deps;
}

// [defect * nx + r][local variable]: defect j's row r is D(j, .) on the nodes' state r and
// E(j, k) h f(z_k) on the points it weights, so it depends on those points' z.
Uses defect_uses(const SegmentShape& g, const Uses& deps) {
  const CollocationScheme& sc = *g.scheme;
  Uses uses(g.ndef * g.nx, std::vector<bool>(g.nv, false));
  for (int j = 0; j < g.ndef; ++j)
    for (int r = 0; r < g.nx; ++r) {
      auto& u = uses[j * g.nx + r];
      for (int i = 0; i < g.nn; ++i)
        if (sc.D(j, i) != 0.0) u[g.local_state(i, r)] = true;
      for (int k = 0; k < g.P; ++k)
        if (sc.E(j, k) != 0.0)
          for (int a = 0; a < g.nv; ++a) u[a] = u[a] || deps[k][a];
      for (int a = g.local_t0(); a < g.nv; ++a) u[a] = true;  // through h and the time of each point
    }
  return uses;
}

// [a * nv + b]: the entries of the segment's Hessian block that are numbered. Dense, except for
// a scheme of exact patterns: there the pairs within one weighted point's z.
std::vector<char> hessian_uses(const SegmentShape& g, const Uses& deps) {
  const CollocationScheme& sc = *g.scheme;
  std::vector<char> used(static_cast<size_t>(g.nv) * g.nv, sc.exact_pattern ? 0 : 1);
  if (!sc.exact_pattern) return used;
  for (int k = 0; k < g.P; ++k) {
    bool weighted = sc.quadrature[k] != 0.0 || !sc.is_node[k];
    for (int j = 0; j < g.ndef; ++j) weighted = weighted || sc.E(j, k) != 0.0;
    if (!weighted) continue;
    for (int a = 0; a < g.nv; ++a)
      if (deps[k][a])
        for (int b = 0; b < g.nv; ++b)
          if (deps[k][b]) used[a * g.nv + b] = 1;
  }
  return used;
}

// Segment s's defect entries, then its collocation points' path entries.
void number_segment_jacobian(const PhaseLayout& L, int s, const Uses& deps, SparsityBuilder& entries,
                             PhaseStructure& st) {
  const SegmentShape& g = L.shape(s);
  const CollocationScheme& sc = *g.scheme;
  const Uses uses = defect_uses(g, deps);
  const auto& sv = L.seg_vars[s];
  std::vector<int>& idx = st.defect_jidx[s];
  idx.assign(g.ndef * L.nx * g.nv, -1);
  for (int j = 0; j < g.ndef; ++j)
    for (int r = 0; r < L.nx; ++r) {
      const int row = L.defect_row(s, j, r);
      for (int a = 0; a < g.nv; ++a)
        if (uses[j * L.nx + r][a]) idx[(j * L.nx + r) * g.nv + a] = entries.jacobian_entry(row, sv[a]);
    }
  std::vector<int> pattern;
  for (int e = 0; e < g.ndef * L.nx * g.nv; ++e)
    if (idx[e] >= 0) pattern.push_back(e);
  if (st.defect_patterns.empty() || st.defect_patterns.back() != pattern)
    st.defect_patterns.push_back(std::move(pattern));
  st.defect_pattern_of.push_back(static_cast<int>(st.defect_patterns.size()) - 1);
  const std::vector<int>& own = st.defect_patterns.back();
  const int first = own.empty() ? -1 : idx[own[0]];
  bool consecutive = true;
  for (size_t k = 0; k < own.size() && consecutive; ++k)
    consecutive = idx[own[k]] == first + static_cast<int>(k);
  st.defect_first.push_back(consecutive ? first : -1);
  st.cpath_jidx[s].assign(g.nc * L.npath * g.nv, -1);
  for (int ci = 0; ci < g.nc; ++ci) {
    const int c = sc.colloc[ci];
    const int k = L.point(s, c);
    for (int i = 0; i < L.npath; ++i) {
      const int row = L.path_row(k, i);
      for (int a = 0; a < g.nv; ++a) {
        // A path constraint at c does not depend on another collocation point's controls.
        const int control_point = (a - g.local_control(0, 0)) / std::max(L.nu, 1);
        const bool other_colloc_u = a >= g.local_control(0, 0) && a < g.local_t0() &&
                                    !sc.is_node[control_point] && control_point != c;
        if (!other_colloc_u)
          st.cpath_jidx[s][(ci * L.npath + i) * g.nv + a] = entries.jacobian_entry(row, sv[a]);
      }
    }
  }
}

using TouchedBy = std::unordered_map<std::pair<int, int>, int, SparsityBuilder::PairHash>;

std::pair<int, int> lower_key(int a, int b) { return {std::max(a, b), std::min(a, b)}; }

// Per lower-triangle entry of the segments' Hessian blocks: the one segment that adds to it, or -1.
TouchedBy hessian_owners(const PhaseLayout& L, const std::vector<std::vector<char>>& used) {
  TouchedBy touched_by;
  for (int s = 0; s < L.S; ++s)
    for (int a = 0; a < L.shape(s).nv; ++a)
      for (int b = 0; b <= a; ++b) {
        if (!used[s][a * L.shape(s).nv + b]) continue;
        const auto [it, first] = touched_by.try_emplace(lower_key(L.seg_vars[s][a], L.seg_vars[s][b]), s);
        if (!first && it->second != s) it->second = -1;
      }
  return touched_by;
}

// Segment s's own Hessian entries first (numbered consecutively when new), then the shared ones,
// column by column of the lower triangle: the order of the block in memory (column-major), so
// that the own run's copy reads it in sequence.
void number_segment_hessian(const PhaseLayout& L, const TouchedBy& touched_by, const std::vector<char>& used,
                            int s, SparsityBuilder& entries, PhaseStructure& st) {
  const auto& sv = L.seg_vars[s];
  const int nv = L.shape(s).nv;
  std::vector<int> at;
  int first = -1;
  for (int b = 0; b < nv; ++b)
    for (int a = b; a < nv; ++a) {
      if (!used[a * nv + b] || touched_by.at(lower_key(sv[a], sv[b])) != s) continue;
      const int next = entries.hessian_entries();
      const int entry = entries.hessian_entry(sv[a], sv[b]);
      if (entry == next && (first < 0 || entry == first + static_cast<int>(at.size()))) {
        if (first < 0) first = entry;
        at.push_back(a + b * nv);
      } else {
        st.seg_hown[s].push_back({a + b * nv, entry});
      }
    }
  for (int b = 0; b < nv; ++b)
    for (int a = b; a < nv; ++a)
      if (used[a * nv + b] && touched_by.at(lower_key(sv[a], sv[b])) != s)
        st.seg_hshared[s].push_back({a + b * nv, entries.hessian_entry(sv[a], sv[b])});
  if (at.empty()) return;
  std::vector<PhaseStructure::Span> spans;
  for (const int a : at)
    if (!spans.empty() && spans.back().at + spans.back().n == a)
      ++spans.back().n;
    else
      spans.push_back({a, 1});
  if (st.own_patterns.empty() || st.own_patterns.back() != spans) st.own_patterns.push_back(std::move(spans));
  st.seg_own_run[s] = {static_cast<int>(st.own_patterns.size()) - 1, first, static_cast<int>(at.size())};
}

// Node points: path constraints on [X, U, t0, tf, p].
void number_node_path_entries(const PhaseLayout& L, SparsityBuilder& entries, PhaseStructure& st) {
  st.npath_jidx.assign(L.npts, {});
  st.point_hidx.assign(L.npts, {});
  for (int k = 0; k < L.npts; ++k) {
    if (!L.has_states(k) || L.npath == 0) continue;
    const auto& pv = L.point_vars[k];
    const int w = static_cast<int>(pv.size());
    st.npath_jidx[k].resize(L.npath * w);
    for (int i = 0; i < L.npath; ++i)
      for (int a = 0; a < w; ++a)
        st.npath_jidx[k][i * w + a] = entries.jacobian_entry(L.path_row(k, i), pv[a]);
    st.point_hidx[k].assign(w * w, -1);
    for (int a = 0; a < w; ++a)
      for (int b = 0; b <= a; ++b) st.point_hidx[k][a * w + b] = entries.hessian_entry(pv[a], pv[b]);
  }
}

// Integral constraints: each segment's quadrature reads its weighted points' z and, through h, the times.
void number_integral_entries(const PhaseLayout& L, SparsityBuilder& entries, PhaseStructure& st) {
  st.integral_jidx.assign(L.S, {});
  if (L.nint == 0) return;
  std::unordered_set<int> listed;
  for (int s = 0; s < L.S; ++s) {
    const SegmentShape& g = L.shape(s);
    const Uses deps = point_dependencies(g);
    std::vector<bool> used(g.nv, false);
    for (int j = 0; j < g.P; ++j)
      if (g.scheme->quadrature[j] != 0.0)
        for (int a = 0; a < g.nv; ++a) used[a] = used[a] || deps[j][a];
    for (int a = g.local_t0(); a < g.nv; ++a) used[a] = true;
    st.integral_jidx[s].assign(L.nint * g.nv, -1);
    for (int i = 0; i < L.nint; ++i)
      for (int a = 0; a < g.nv; ++a) {
        if (!used[a]) continue;
        const int row = L.integral_row(i), col = L.seg_vars[s][a];
        const int e = st.integral_jidx[s][i * g.nv + a] = entries.jacobian_entry(row, col);
        if (listed.insert(e).second) st.integral_entries.push_back({e, row, col});
      }
  }
}

}  // namespace

PhaseStructure number_phase_entries(const PhaseLayout& L, SparsityBuilder& entries) {
  PhaseStructure st;
  st.defect_jidx.resize(L.S);
  st.cpath_jidx.resize(L.S);
  // What each point of a segment depends on, once per segment: its defects' and its Hessian's entries.
  std::vector<std::vector<char>> used(L.S);
  for (int s = 0; s < L.S; ++s) {
    const Uses deps = point_dependencies(L.shape(s));
    number_segment_jacobian(L, s, deps, entries, st);
    used[s] = hessian_uses(L.shape(s), deps);
  }
  const TouchedBy touched_by = hessian_owners(L, used);
  st.seg_hown.assign(L.S, {});
  st.seg_hshared.assign(L.S, {});
  st.seg_own_run.assign(L.S, {});
  for (int s = 0; s < L.S; ++s) number_segment_hessian(L, touched_by, used[s], s, entries, st);
  number_node_path_entries(L, entries, st);
  number_integral_entries(L, entries, st);
  return st;
}

std::vector<std::pair<int, int>> complement_ranges(int size, const std::vector<std::pair<int, int>>& ranges) {
  std::vector<char> mark(size, 0);
  for (const auto& [first, end] : ranges) std::fill(mark.begin() + first, mark.begin() + end, 1);
  std::vector<std::pair<int, int>> r;
  for (int k = 0; k < size;) {
    if (mark[k]) {
      ++k;
      continue;
    }
    int e = k;
    while (e < size && !mark[e]) ++e;
    r.push_back({k, e});
    k = e;
  }
  return r;
}

}  // namespace lobatto::collocation
