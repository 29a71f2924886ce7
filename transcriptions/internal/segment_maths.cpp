#include "transcriptions/internal/segment_maths.h"

#include <algorithm>

#include "transcriptions/internal/collocation_kernels.h"

namespace lobatto::collocation {

void Segment::prepare(const std::vector<PointEval>& nodes, SegmentWorkspace& ws) const {
  const PhaseLayout& L = layout;
  ws.pe.resize(shape.P);
  for (int j = 0; j < shape.P; ++j) {
    if (scheme.is_node[j]) {
      ws.pe[j] = &nodes[L.point(s, j)];
      continue;
    }
    const auto ci = std::find(scheme.colloc.begin(), scheme.colloc.end(), j) - scheme.colloc.begin();
    ws.pe[j] = col + ci;
  }
  ws.dh.setZero(shape.nv);
  ws.dh[shape.local_t0()] = -sigma_s;
  ws.dh[shape.local_tf()] = sigma_s;
}

double segment_values(const Segment& seg, const double* x, double* g, SegmentWorkspace& ws) {
  const PhaseLayout& L = seg.layout;
  const SegmentShape& sh = seg.shape;
  const CollocationScheme& sc = seg.scheme;
  const int nx = L.nx, s = seg.s;
  const auto& pe = ws.pe;
  ws.defect.resize(sh.ndef);
  for (int jd = 0; jd < sh.ndef && g; ++jd) {
    Eigen::VectorXd& defect = ws.defect[jd];
    defect.setZero(nx);
    for (int i = 0; i < sh.nn; ++i)
      defect += sc.D(jd, i) * Eigen::Map<const Eigen::VectorXd>(x + L.xvar[L.point(s, sc.nodes[i])], nx);
    for (int j = 0; j < sh.P; ++j)
      if (sc.E(jd, j) != 0.0) defect += seg.h * sc.E(jd, j) * pe[j]->q.head(nx);
    for (int r = 0; r < nx; ++r) g[L.defect_row(s, jd, r)] = defect[r];
  }
  if (g)
    for (int ci = 0; ci < sh.nc; ++ci)
      for (int i = 0; i < L.npath; ++i) g[L.path_row(L.point(s, sc.colloc[ci]), i)] = seg.col[ci].q[nx + i];
  return seg.functions.lrow >= 0 ? segment_quadrature(seg, seg.functions.lrow, ws) : 0.0;
}

double segment_quadrature(const Segment& seg, int row, const SegmentWorkspace& ws) {
  double sum = 0;
  for (int j = 0; j < seg.shape.P;
       ++j)  // (a point of weight 0, Radau's start, does not enter: not even a NaN)
    if (seg.scheme.quadrature[j] != 0.0) sum += seg.scheme.quadrature[j] * ws.pe[j]->q[row];
  return sum;
}

namespace {

// Point j's z = [x, u, p, t] in terms of the segment's variables v: x is a node's own state
// (nodes) or the interpolant (collocation points, Zp's dense rows Zx); u and p select
// contiguous columns; t = (1 - tau) t0 + tau tf. A selection is a block copy, not a product.
struct Run {
  int z, v, n;  // z rows [z, z + n) select v columns [v, v + n)
};
int runs_of(const SegmentShape& L, int j, int node_index, Run* r) {
  int k = 0;
  if (node_index >= 0) r[k++] = {0, L.local_state(node_index, 0), L.nx};
  if (L.nu > 0) r[k++] = {L.nx, L.local_control(j, 0), L.nu};
  if (L.np > 0) r[k++] = {L.nx + L.nu, L.local_parameter(0), L.np};
  return k;
}

// Row-major M (rows x nv) += A Pr for Pr: the runs of rows >= nx and the time row (A: rows x m).
template <class Out, class In>
void add_rest_columns(const SegmentShape& L, Out& M, const In& A, const Run* r, int k, double tk) {
  for (int p = 0; p < k; ++p)
    if (r[p].z >= L.nx) M.middleCols(r[p].v, r[p].n) += A.middleCols(r[p].z, r[p].n);
  M.col(L.local_t0()) += (1 - tk) * A.col(L.m - 1);
  M.col(L.local_tf()) += tk * A.col(L.m - 1);
}

// A term e_c v^T + v e_c^T (a row and a column of H) on H's lower triangle: H is column-major,
// so row c is strided.
void add_row_and_column(Eigen::MatrixXd& H, int nv, int c, const double* v) {
  double* Hd = H.data();
  for (int b = 0; b < c; ++b) Hd[c + static_cast<size_t>(b) * nv] += v[b];
  double* col = Hd + static_cast<size_t>(c) * nv;
  col[c] += 2 * v[c];
  for (int a = c + 1; a < nv; ++a) col[a] += v[a];
}

// Hs += P^T Hz P for P: the runs and the time row (weights 1 - tau, tau on t0, tf), the time
// rows' part into T0 and Tf (added once per segment by add_row_and_column); blocks wholly above
// the diagonal are skipped (the lower triangle is what is read).
void add_selected(const SegmentShape& L, Eigen::MatrixXd& H, double* T0, double* Tf,
                  const Eigen::MatrixXd& Hz, const Run* r, int k, double tk) {
  const int t0c = L.local_t0(), tfc = L.local_tf(), zt = L.m - 1, nv = L.nv, m = L.m;
  for (int p = 0; p < k; ++p) {
    for (int q = 0; q < k; ++q) {
      if (r[p].v + r[p].n <= r[q].v) continue;
      // H.block(r[p].v, r[q].v, ...) += Hz.block(r[p].z, r[q].z, ...), written out: Eigen's
      // blocks of a few rows cost more to set up than to add.
      for (int c = 0; c < r[q].n; ++c) {
        double* to = H.data() + static_cast<size_t>(r[q].v + c) * nv + r[p].v;
        const double* from = Hz.data() + static_cast<size_t>(r[q].z + c) * m + r[p].z;
        for (int i = 0; i < r[p].n; ++i) to[i] += from[i];
      }
    }
    const double* hz = Hz.data() + static_cast<size_t>(zt) * m + r[p].z;
    for (int i = 0; i < r[p].n; ++i) {
      T0[r[p].v + i] += (1 - tk) * hz[i];
      Tf[r[p].v + i] += tk * hz[i];
    }
  }
  // (t0, t0) and (tf, tf) are added twice by add_row_and_column, (tf, t0) once from T0.
  const double htt = Hz(zt, zt);
  T0[t0c] += 0.5 * (1 - tk) * (1 - tk) * htt;
  Tf[tfc] += 0.5 * tk * tk * htt;
  T0[tfc] += (1 - tk) * tk * htt;
}

double tau_of(const Segment& seg, int j) { return seg.layout.tau[seg.layout.point(seg.s, j)]; }

}  // namespace

// A node's Zp is a selection, so its GZ is a scatter of G's columns; only the collocation points
// (interpolated states) need matrix products.
void segment_chain(const Segment& seg, bool first_order, std::vector<RowMatrix>& Zx_of,
                   SegmentWorkspace& ws) {
  const PhaseLayout& L = seg.layout;
  const SegmentShape& sh = seg.shape;
  const CollocationScheme& sc = seg.scheme;
  const int nx = L.nx, nv = sh.nv, m = L.m, nq = seg.functions.nq;
  const auto& pe = ws.pe;
  Zx_of.resize(sh.nc);
  ws.GZ.resize(sh.P);
  Run runs[3];
  for (int i = 0; i < sh.nn; ++i) {
    const int j = sc.nodes[i];
    RowMatrix& Gj = ws.GZ[j];
    Gj.setZero(nq, nv);
    const int k = runs_of(sh, j, i, runs);
    for (int p = 0; p < k; ++p)
      Gj.middleCols(runs[p].v, runs[p].n) = pe[j]->G.middleCols(runs[p].z, runs[p].n);
    const double tk = tau_of(seg, j);
    Gj.col(sh.local_t0()) += (1 - tk) * pe[j]->G.col(m - 1);
    Gj.col(sh.local_tf()) += tk * pe[j]->G.col(m - 1);
  }
  for (int ci = 0; ci < sh.nc; ++ci) {
    const int j = sc.colloc[ci];
    RowMatrix& Z = Zx_of[ci];
    Z.setZero(nx, nv);
    ws.BF.setZero(nx);
    for (int i = 0; i < sh.nn; ++i) {
      const int jn = sc.nodes[i];
      Z.block(0, sh.local_state(i, 0), nx, nx).diagonal().array() += sc.A(ci, i);
      Z += (seg.h * sc.B(ci, i)) * ws.GZ[jn].topRows(nx);
      ws.BF += sc.B(ci, i) * pe[jn]->q.head(nx);
    }
    Z.col(sh.local_t0()) -= seg.sigma_s * ws.BF;  // Z += BF * dh
    Z.col(sh.local_tf()) += seg.sigma_s * ws.BF;
    if (!first_order) continue;  // the Hessian needs Zx alone
    // GZ = G Zp: Zx is dense, the other rows of Zp select columns.
    ws.GZ[j].resize(nq, nv);
    kernels::row_combination(seg.col[ci].G.data(), nq, nq, nx, Z.data(), nv, ws.GZ[j].data());
    add_rest_columns(sh, ws.GZ[j], seg.col[ci].G, runs, runs_of(sh, j, -1, runs), tau_of(seg, j));
  }
}

RowMatrix& defect_jacobian(const Segment& seg, int jd, SegmentWorkspace& ws) {
  const PhaseLayout& L = seg.layout;
  const SegmentShape& sh = seg.shape;
  const CollocationScheme& sc = seg.scheme;
  const int nx = L.nx;
  RowMatrix& Jd = ws.Jd;
  Jd.setZero(nx, sh.nv);
  ws.EF.setZero(nx);
  for (int i = 0; i < sh.nn; ++i) Jd.block(0, sh.local_state(i, 0), nx, nx).diagonal().array() += sc.D(jd, i);
  for (int j = 0; j < sh.P; ++j) {
    if (sc.E(jd, j) == 0.0) continue;
    Jd += (seg.h * sc.E(jd, j)) * ws.GZ[j].topRows(nx);
    ws.EF += sc.E(jd, j) * ws.pe[j]->q.head(nx);
  }
  Jd.col(sh.local_t0()) -= seg.sigma_s * ws.EF;
  Jd.col(sh.local_tf()) += seg.sigma_s * ws.EF;
  return Jd;
}

void integrand_gradient(const Segment& seg, double quadrature, const SegmentWorkspace& ws,
                        Eigen::RowVectorXd& gL) {
  gL.resize(seg.shape.nv);
  quadrature_gradient(seg, seg.functions.lrow, quadrature, ws, gL);
}

void quadrature_gradient(const Segment& seg, int row, double quadrature, const SegmentWorkspace& ws,
                         Eigen::Ref<Eigen::RowVectorXd> out) {
  out = quadrature * ws.dh;
  for (int j = 0; j < seg.shape.P; ++j)
    if (seg.scheme.quadrature[j] != 0.0) out += (seg.h * seg.scheme.quadrature[j]) * ws.GZ[j].row(row);
}

namespace {

// Collocation point ci's terms: Zp^T Hz Zp with Zp = [Zx; Zr] (Zx, the state rows, dense; Zr
// selecting columns), so Zx^T Hxx Zx is the one matrix product and the Zr terms are block
// additions; and rr = alpha^T G Zp, whose term dh^T rr + rr^T dh is summed into rsum.
void add_collocation_point_hessian(const Segment& seg, int ci, const double* lambda, const RowMatrix& Zx,
                                   SegmentWorkspace& ws) {
  const PhaseLayout& L = seg.layout;
  const SegmentShape& sh = seg.shape;
  const int nx = L.nx, nv = sh.nv, m = L.m, nq = seg.functions.nq;
  const int j = seg.scheme.colloc[ci];
  const PointEval& col = seg.col[ci];
  ws.omega = seg.h * ws.alpha[j];
  for (int i = 0; i < L.npath; ++i) ws.omega[nx + i] += lambda[L.path_row(L.point(seg.s, j), i)];
  ws.wc[ci].noalias() = col.G.leftCols(nx).transpose() * ws.omega;
  weighted_hessian(col, ws.omega.data(), nq, m, ws.Hz, ws.hz_scratch);
  ws.W.resize(nx, nv);
  kernels::row_combination(ws.Hz.data(), m, nx, nx, Zx.data(), nv, ws.W.data());
  kernels::add_lower_xty(Zx.data(), ws.W.data(), nx, nv, ws.Hs.data());
  ws.C.resize(m - nx, nv);  // Hrx Zx
  kernels::row_combination(ws.Hz.data() + nx, m, m - nx, nx, Zx.data(), nv, ws.C.data());
  Run runs[3];
  const int k = runs_of(sh, j, -1, runs);
  // Zr^T (Hrx Zx) and its transpose
  for (int p = 0; p < k; ++p)
    for (int i = 0; i < runs[p].n; ++i)
      add_row_and_column(ws.Hs, nv, runs[p].v + i, ws.C.row(runs[p].z - nx + i).data());
  const double tk = tau_of(seg, j);
  ws.T0 += (1 - tk) * ws.C.row(m - 1 - nx).transpose();
  ws.Tf += tk * ws.C.row(m - 1 - nx).transpose();
  add_selected(sh, ws.Hs, ws.T0.data(), ws.Tf.data(), ws.Hz, runs, k, tk);  // Zr^T Hrr Zr
  // rr = alpha^T G Zp = (G^T alpha)^T [Zx; Zr]
  kernels::transposed_times(col.G, ws.alpha[j], ws.gw);
  ws.rr.resize(nv);
  kernels::row_combination(ws.gw.data(), 1, 1, nx, Zx.data(), nv, ws.rr.data());
  add_rest_columns(sh, ws.rr, ws.gw.transpose(), runs, k, tk);
  ws.rsum += ws.rr.transpose();
}

// Node i's terms: its own weights and the collocation points' through the interpolant (B); its Zp
// is a selection.
void add_node_hessian(const Segment& seg, int i, SegmentWorkspace& ws) {
  const PhaseLayout& L = seg.layout;
  const SegmentShape& sh = seg.shape;
  const CollocationScheme& sc = seg.scheme;
  const int nx = L.nx, m = L.m;
  const int j = sc.nodes[i];
  ws.eta = ws.alpha[j];
  for (int ci = 0; ci < sh.nc; ++ci) ws.eta.head(nx) += sc.B(ci, i) * ws.wc[ci];
  if ((ws.eta.array() == 0.0).all()) return;  // a node no term weights (Radau's start): its H must not enter
  ws.omega = seg.h * ws.eta;
  weighted_hessian(*ws.pe[j], ws.omega.data(), seg.functions.nq, m, ws.Hz, ws.hz_scratch);
  Run runs[3];
  const int k = runs_of(sh, j, i, runs);
  const double tk = tau_of(seg, j);
  add_selected(sh, ws.Hs, ws.T0.data(), ws.Tf.data(), ws.Hz, runs, k, tk);
  // rr = eta^T G Zp, a scatter of G^T eta
  kernels::transposed_times(ws.pe[j]->G, ws.eta, ws.gw);
  for (int p = 0; p < k; ++p) ws.rsum.segment(runs[p].v, runs[p].n) += ws.gw.segment(runs[p].z, runs[p].n);
  ws.rsum[sh.local_t0()] += (1 - tk) * ws.gw[m - 1];
  ws.rsum[sh.local_tf()] += tk * ws.gw[m - 1];
}

}  // namespace

void segment_hessian(const Segment& seg, double sigma_sign, const double* lambda,
                     const std::vector<RowMatrix>& Zx, SegmentWorkspace& ws) {
  const PhaseLayout& L = seg.layout;
  const SegmentShape& sh = seg.shape;
  const CollocationScheme& sc = seg.scheme;
  const int nx = L.nx, nv = sh.nv;
  ws.alpha.resize(sh.P);  // multiplied by h
  for (int j = 0; j < sh.P; ++j) {
    ws.alpha[j].setZero(seg.functions.nq);
    for (int jd = 0; jd < sh.ndef; ++jd)
      if (sc.E(jd, j) != 0.0)
        ws.alpha[j].head(nx) +=
            sc.E(jd, j) * Eigen::Map<const Eigen::VectorXd>(lambda + L.defect_row(seg.s, jd, 0), nx);
    if (seg.functions.lrow >= 0) ws.alpha[j][seg.functions.lrow] = sigma_sign * sc.quadrature[j];
    for (int i = 0; i < L.nint; ++i)
      ws.alpha[j][seg.functions.irow + i] = lambda[L.integral_row(i)] * sc.quadrature[j];
  }
  ws.Hs.setZero(nv, nv);
  // T0, Tf: the rows of t0 and tf; rsum: the sum of the points' rr, whose term dh^T rr + rr^T dh
  // is a time row's too.
  ws.T0.setZero(nv);
  ws.Tf.setZero(nv);
  ws.rsum.setZero(nv);
  ws.wc.resize(sh.nc);
  for (int ci = 0; ci < sh.nc; ++ci) add_collocation_point_hessian(seg, ci, lambda, Zx[ci], ws);
  for (int i = 0; i < sh.nn; ++i) add_node_hessian(seg, i, ws);
  ws.T0 += ws.dh[sh.local_t0()] * ws.rsum;
  ws.Tf += ws.dh[sh.local_tf()] * ws.rsum;
  add_row_and_column(ws.Hs, nv, sh.local_t0(), ws.T0.data());
  add_row_and_column(ws.Hs, nv, sh.local_tf(), ws.Tf.data());
}

}  // namespace lobatto::collocation
