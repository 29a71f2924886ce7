#include "transcriptions/collocation_nlp.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <unordered_map>
#include <utility>

#include "framework/errors.h"
#include "framework/parallel_for.h"
#include "transcriptions/internal/collocation_kernels.h"

namespace lobatto {

struct CollocationNlp::Block {
  std::string name;
  SmoothFunctionPtr fn;
  std::vector<int> zmap;  // global variable of each input
  int row0 = -1;          // first constraint row; -1 for the objective
  std::vector<int> jidx;  // [output * inputs + input] -> Jacobian entry
  std::vector<int> hidx;  // [a * inputs + b], a >= b -> Hessian entry
  // The last second-order evaluation (eval_endpoints): its inputs, values, Jacobian (row-major)
  // and packed Hessians, reused by the next second-order evaluation at the same inputs.
  std::vector<double> at, out, J, Hp;
  bool evaluated = false;
};

namespace {
// The stacked per-point function q = [f, path..., L] at one point, with its derivatives.
struct PointEval {
  Eigen::VectorXd q;
  Eigen::MatrixXd G;       // nq x m
  std::vector<double> Hp;  // nq packed lower triangles of m x m (SmoothFunction::hessians_packed)
};

// Hz = sum_q w_q H_q (m x m) from a point's packed Hessians; scratch: for m > 16 (the kernel's).
void weighted_hessian(const PointEval& e, const double* w, int nq, int m, Eigen::MatrixXd& Hz,
                      std::vector<double>& scratch) {
  Hz.resize(m, m);
  kernels::weighted_hessian(e.Hp.data(), w, nq, m, Hz.data(), scratch);
}
}  // namespace

// Row-major: the chain's matrices are added and scaled a whole block of state rows at a time.
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct CollocationNlp::PhaseData {
  int nx = 0, nu = 0, np = 0, m = 0;  // m = width of z = [x, u, p, t]
  int S = 0, P = 0, npts = 0, nn = 0, nc = 0, ndef = 0;
  std::vector<double> tau;      // per point: fraction of the phase
  std::vector<double> seg_len;  // per segment: fraction of the phase
  std::vector<int> xvar, uvar;  // per point: first state / control variable (-1: none)
  int t0v = -1, tfv = -1;
  SmoothFunctionPtr dyn, integrand;
  std::vector<Phase::PointPiece> path;
  int npath = 0, nq = 0;
  int defect_row0 = 0, path_row0 = 0;
  int nv = 0;                              // segment-local variables
  std::vector<std::vector<int>> seg_vars;  // [s][local] -> global
  std::vector<std::vector<int>> defect_jidx, cpath_jidx;
  // A segment's defect Jacobian entries are numbered consecutively as finish_structure creates
  // them, in the order of its row-major (defect, state, v) blocks: defect_first[s] is the first,
  // and defect_pattern (shared: which entries a defect has does not depend on the segment) their
  // positions in the blocks, so the pass writes them in sequence instead of through defect_jidx
  // (the scatter was a fifth of the Jacobian's chain rule). -1: numbered otherwise, scattered.
  std::vector<int> defect_first, defect_pattern;
  // Per segment, the terms of its Hessian block (lower triangle) that no other segment of the
  // phase adds to (own) and the others (shared): with several threads a segment adds its own
  // terms itself and leaves the shared ones' values (seg_shared_values, in the order of
  // seg_hshared) for the sum in segment order after the sweep.
  struct HessianTerm {
    int at;     // in the segment's column-major nv x nv block
    int entry;  // in the NLP's Hessian values
  };
  std::vector<std::vector<HessianTerm>> seg_hown, seg_hshared;
  // Most of a segment's own terms are one run of consecutive Hessian entries, in the order of the
  // block's lower triangle (finish_structure numbers them so), copied from the block's stretches
  // of consecutive positions (Span: n values from at on) in turn, with a pattern of stretches
  // that segments alike share. seg_hown holds the others (entries that existed before, e.g.
  // parameters' of an earlier phase). The pass then streams the Hessian's values instead of
  // reading an index per term (half a megabyte for the lunar mesh).
  struct Span {
    int at, n;
    bool operator==(const Span&) const = default;
  };
  struct OwnRun {
    int pattern = -1, first = 0, count = 0;
  };
  std::vector<OwnRun> seg_own_run;
  std::vector<std::vector<Span>> own_patterns;
  std::vector<std::vector<double>> seg_shared_values;
  std::vector<std::vector<int>> point_vars, npath_jidx, point_hidx;  // node points, [X U t0 tf p]
  std::vector<Block> boundary;
  // The last point evaluations (nodes by point, collocation points by segment), the x they are
  // at and the derivative order they hold (-1: none): reused by the next call at the same x that
  // needs the same order (the Hessian after a Jacobian that computed second derivatives). Values
  // alone are kept apart, so that a constraint evaluation between a Jacobian and the Hessian at
  // the same x (Ipopt's first iteration has one) leaves the second derivatives in place.
  struct PointEvals {
    std::vector<PointEval> node, col;
    std::vector<double> x;
    int level = -1;
  };
  PointEvals values_only, with_derivatives;
  // Per segment (per thread with one), what eval_phase's segments share: objective and its
  // gradient, added in segment order after the parallel sweep (the Hessian's shared terms:
  // seg_shared_values above).
  std::vector<double> seg_obj;
  std::vector<Eigen::RowVectorXd> seg_grad;
  // Per segment and collocation point: Zx = d x_c / d v, the dense rows of d z / d v (eval_phase),
  // kept from a Jacobian's pass for the Hessian's at the same x (chain_valid) instead of being
  // formed twice. (The rest of the chain, G Zp, is the Jacobian's alone: the Hessian needs only
  // row vectors of it, formed from G^T w; keeping it too tripled what the Hessian pass reads.)
  std::vector<std::vector<RowMatrix>> seg_Zx;
  bool chain_valid = false;
  // segment-local offsets
  int lx(int node, int r) const { return node * nx + r; }
  int lu(int point, int r) const { return nn * nx + point * nu + r; }
  int lt0() const { return nn * nx + P * nu; }
  int ltf() const { return lt0() + 1; }
  int lp(int q) const { return lt0() + 2 + q; }
};

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

double clip(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

double magnitude_floor(double m, double lo, double hi) {
  if (m > 1e-12) return m;
  const double b = std::max(std::isfinite(lo) ? std::abs(lo) : 0.0, std::isfinite(hi) ? std::abs(hi) : 0.0);
  return b > 1e-12 ? b : 1.0;
}

}  // namespace

// Evaluates the stacked per-point function q = [f, path..., L] at z.
static void eval_point(const std::vector<SmoothFunctionPtr>& pieces, int m, int nq, const double* z,
                       int level, PointEval& e) {
  e.q.resize(nq);
  if (level >= 1) e.G.resize(nq, m);
  const int np = m * (m + 1) / 2;
  if (level >= 2) e.Hp.resize(static_cast<size_t>(nq) * np);
  int row = 0;
  thread_local std::vector<double> J;
  for (const auto& fn : pieces) {
    const int k = fn->outputs();
    if (level == 0) {
      fn->value(z, e.q.data() + row);
    } else if (level == 1) {
      J.resize(k * m);
      fn->jacobian(z, e.q.data() + row, J.data());
      for (int a = 0; a < k; ++a)
        for (int b = 0; b < m; ++b) e.G(row + a, b) = J[a * m + b];
    } else {
      J.resize(k * m);
      fn->hessians_packed(z, e.q.data() + row, J.data(), e.Hp.data() + static_cast<size_t>(row) * np);
      for (int a = 0; a < k; ++a)
        for (int b = 0; b < m; ++b) e.G(row + a, b) = J[a * m + b];
    }
    row += k;
  }
}

CollocationNlp::CollocationNlp(const Problem& problem, CollocationScheme scheme)
    : problem_(problem), scheme_(std::move(scheme)) {
  if (problem_.num_phases() == 0) throw InputError("the problem has no phases");
  phases_.resize(problem_.num_phases());
  for (int ip = 0; ip < problem_.num_phases(); ++ip) build_phase(ip);
  for (const auto& par : problem_.parameters()) {
    param_var_.push_back(num_variables());
    x_lower.push_back(par.lower);
    x_upper.push_back(par.upper);
    x0_.push_back(clip(par.guess, par.lower, par.upper));
    variable_scale_hint.push_back(par.scale > 0 ? par.scale
                                                : magnitude_floor(std::abs(par.guess), par.lower, par.upper));
    var_names_.push_back("parameter " + par.name);
  }
  // Per-phase constraint rows, then endpoint blocks.
  for (int ip = 0; ip < problem_.num_phases(); ++ip) {
    PhaseData& pd = phases_[ip];
    const Phase& ph = problem_.phase(ip);
    pd.defect_row0 = num_constraints();
    for (int s = 0; s < pd.S; ++s)
      for (int j = 0; j < pd.ndef; ++j)
        for (int r = 0; r < pd.nx; ++r) {
          g_lower.push_back(0.0);
          g_upper.push_back(0.0);
          constraint_scale_hint.push_back(variable_scale_hint[pd.xvar[0] + r]);
          std::string name =
              ph.name() + ": defect of " + ph.state_specs()[r].name + " in segment " + std::to_string(s);
          if (pd.ndef > 1)
            name.append(1, '.').append(std::to_string(j));  // (GCC 12's -Wrestrict misfires on "." + s)
          con_names_.push_back(std::move(name));
        }
    pd.path_row0 = num_constraints();
    for (int k = 0; k < pd.npts; ++k)
      for (int i = 0; i < pd.npath; ++i) {
        g_lower.push_back(pd.path[i].lower[0]);
        g_upper.push_back(pd.path[i].upper[0]);
        constraint_scale_hint.push_back(0.0);
        con_names_.push_back(ph.name() + ": path '" + pd.path[i].name + "' at point " + std::to_string(k) +
                             " (tau " + fmt(pd.tau[k]) + ")");
      }
  }
  build_endpoint_blocks();
  finish_structure();
}

CollocationNlp::~CollocationNlp() = default;

void CollocationNlp::build_phase(int ip) {
  const Phase& ph = problem_.phase(ip);
  PhaseData& pd = phases_[ip];
  const int np = static_cast<int>(problem_.parameters().size());
  pd.nx = ph.num_states();
  pd.nu = ph.num_controls();
  pd.np = np;
  pd.m = pd.nx + pd.nu + np + 1;
  if (pd.nx == 0) throw InputError("phase '" + ph.name() + "' has no states");
  if (!ph.final_time_given())
    throw InputError("phase '" + ph.name() +
                     "' has no final time: call time(t0, tf) for fixed times, or "
                     "final_time(lower, upper[, guess]) (and initial_time(...) if it is not a fixed 0)");
  if (pd.m > 24)
    throw InputError("phase '" + ph.name() + "': states + controls + parameters + 1 = " +
                     std::to_string(pd.m) + " exceeds 24, the widest per-point derivative compiled");
  pd.S = ph.num_segments();
  pd.P = scheme_.points();
  pd.nn = static_cast<int>(scheme_.nodes.size());
  pd.nc = static_cast<int>(scheme_.colloc.size());
  pd.ndef = scheme_.defects();
  pd.npts = pd.S * (pd.P - 1) + 1;
  pd.dyn = ph.dynamics(np);
  pd.path = ph.path_constraints(np);
  pd.integrand = ph.integrand(np);
  pd.npath = static_cast<int>(pd.path.size());
  pd.nq = pd.nx + pd.npath + (pd.integrand ? 1 : 0);
  const auto& mesh = ph.mesh_fractions();
  pd.seg_len = mesh;
  pd.tau.resize(pd.npts);
  double start = 0;
  for (int s = 0; s < pd.S; ++s) {
    for (int j = 0; j < pd.P; ++j) pd.tau[s * (pd.P - 1) + j] = start + mesh[s] * scheme_.s[j];
    start += mesh[s];
  }
  pd.tau.back() = 1.0;

  // Variables: per point [X if node][U], then t0, tf.
  pd.xvar.assign(pd.npts, -1);
  pd.uvar.assign(pd.npts, -1);
  const auto& xs = ph.state_specs();
  const auto& us = ph.control_specs();
  for (int k = 0; k < pd.npts; ++k) {
    const int j = k == 0 ? 0 : (k - 1) % (pd.P - 1) + 1;
    if (scheme_.is_node[j]) {
      pd.xvar[k] = num_variables();
      for (int r = 0; r < pd.nx; ++r) {
        double lo = xs[r].lower, hi = xs[r].upper;
        if (k == 0) lo = ph.initial_lower()[r], hi = ph.initial_upper()[r];
        if (k == pd.npts - 1) lo = ph.final_lower()[r], hi = ph.final_upper()[r];
        x_lower.push_back(lo);
        x_upper.push_back(hi);
        var_names_.push_back(ph.name() + ": " + xs[r].name + " at point " + std::to_string(k));
      }
    }
    pd.uvar[k] = num_variables();
    for (int r = 0; r < pd.nu; ++r) {
      x_lower.push_back(us[r].lower);
      x_upper.push_back(us[r].upper);
      var_names_.push_back(ph.name() + ": " + us[r].name + " at point " + std::to_string(k));
    }
  }
  pd.t0v = num_variables();
  x_lower.push_back(ph.t0().lower);
  x_upper.push_back(ph.t0().upper);
  var_names_.push_back(ph.name() + ": initial time");
  pd.tfv = num_variables();
  x_lower.push_back(ph.tf().lower);
  x_upper.push_back(ph.tf().upper);
  var_names_.push_back(ph.name() + ": final time");

  // Initial point and scale hints.
  x0_.resize(num_variables());
  variable_scale_hint.resize(num_variables());
  const double t0 = ph.t0_guess(), tf = ph.tf_guess();
  x0_[pd.t0v] = clip(t0, ph.t0().lower, ph.t0().upper);
  x0_[pd.tfv] = clip(tf, ph.tf().lower, ph.tf().upper);
  std::vector<double> xa(pd.nx), xb(pd.nx), ug(pd.nu);
  auto pick = [](double lo, double hi, double fallback) {
    if (lo == hi) return lo;
    if (std::isfinite(fallback) && fallback >= lo && fallback <= hi) return fallback;
    if (std::isfinite(lo) && std::isfinite(hi)) return 0.5 * (lo + hi);
    if (std::isfinite(lo)) return std::max(lo, 0.0);
    if (std::isfinite(hi)) return std::min(hi, 0.0);
    return 0.0;
  };
  for (int r = 0; r < pd.nx; ++r) {
    xa[r] = pick(ph.initial_lower()[r], ph.initial_upper()[r], kFree);
    xb[r] = pick(ph.final_lower()[r], ph.final_upper()[r], xa[r]);
  }
  for (int r = 0; r < pd.nu; ++r) ug[r] = pick(us[r].lower, us[r].upper, 0.0);
  const auto& guess = ph.guess();
  for (int k = 0; k < pd.npts; ++k) {
    std::vector<double> xk(pd.nx), uk(pd.nu);
    if (guess) {
      const double tg = guess->initial_time() + pd.tau[k] * (guess->final_time() - guess->initial_time());
      xk = guess->state_at(tg);
      uk = guess->control_at(tg);
    } else {
      for (int r = 0; r < pd.nx; ++r) xk[r] = xa[r] + pd.tau[k] * (xb[r] - xa[r]);
      uk = ug;
    }
    if (pd.xvar[k] >= 0)
      for (int r = 0; r < pd.nx; ++r) {
        const int v = pd.xvar[k] + r;
        x0_[v] = clip(xk[r], x_lower[v], x_upper[v]);
      }
    for (int r = 0; r < pd.nu; ++r) {
      const int v = pd.uvar[k] + r;
      x0_[v] = clip(uk[r], x_lower[v], x_upper[v]);
    }
  }
  // One scale per state and control across the phase, so defects stay consistent.
  for (int r = 0; r < pd.nx; ++r) {
    double mx = 0;
    for (int k = 0; k < pd.npts; ++k)
      if (pd.xvar[k] >= 0) mx = std::max(mx, std::abs(x0_[pd.xvar[k] + r]));
    const double sc = xs[r].scale > 0 ? xs[r].scale : magnitude_floor(mx, xs[r].lower, xs[r].upper);
    for (int k = 0; k < pd.npts; ++k)
      if (pd.xvar[k] >= 0) variable_scale_hint[pd.xvar[k] + r] = sc;
  }
  for (int r = 0; r < pd.nu; ++r) {
    double mx = 0;
    for (int k = 0; k < pd.npts; ++k) mx = std::max(mx, std::abs(x0_[pd.uvar[k] + r]));
    const double sc = us[r].scale > 0 ? us[r].scale : magnitude_floor(mx, us[r].lower, us[r].upper);
    for (int k = 0; k < pd.npts; ++k) variable_scale_hint[pd.uvar[k] + r] = sc;
  }
  const double ts = magnitude_floor(
      std::max({std::abs(x0_[pd.t0v]), std::abs(x0_[pd.tfv]), std::abs(x0_[pd.tfv] - x0_[pd.t0v])}), 0.0,
      0.0);
  variable_scale_hint[pd.t0v] = variable_scale_hint[pd.tfv] = ts;

  // Segment-local variable maps.
  pd.nv = pd.nn * pd.nx + pd.P * pd.nu + 2 + np;
  pd.seg_vars.assign(pd.S, std::vector<int>(pd.nv));
  for (int s = 0; s < pd.S; ++s) {
    auto& sv = pd.seg_vars[s];
    for (int i = 0; i < pd.nn; ++i) {
      const int k = s * (pd.P - 1) + scheme_.nodes[i];
      for (int r = 0; r < pd.nx; ++r) sv[pd.lx(i, r)] = pd.xvar[k] + r;
    }
    for (int j = 0; j < pd.P; ++j)
      for (int r = 0; r < pd.nu; ++r) sv[pd.lu(j, r)] = pd.uvar[s * (pd.P - 1) + j] + r;
    sv[pd.lt0()] = pd.t0v;
    sv[pd.ltf()] = pd.tfv;
  }
  pd.point_vars.assign(pd.npts, {});
}

void CollocationNlp::build_endpoint_blocks() {
  const int np = static_cast<int>(problem_.parameters().size());
  auto first = [&](int ip) { return phases_[ip].xvar.front(); };
  auto last = [&](int ip) { return phases_[ip].xvar.back(); };
  for (int ip = 0; ip < problem_.num_phases(); ++ip) {
    const Phase& ph = problem_.phase(ip);
    PhaseData& pd = phases_[ip];
    for (auto& piece : ph.boundary_constraints(np)) {
      Block b;
      b.name = ph.name() + ": boundary '" + piece.name + "'";
      b.fn = piece.fn;
      if (piece.ends != Phase::Ends::final) {
        for (int r = 0; r < pd.nx; ++r) b.zmap.push_back(first(ip) + r);
        b.zmap.push_back(pd.t0v);
      }
      if (piece.ends != Phase::Ends::initial) {
        for (int r = 0; r < pd.nx; ++r) b.zmap.push_back(last(ip) + r);
        b.zmap.push_back(pd.tfv);
      }
      for (int q = 0; q < np; ++q) b.zmap.push_back(param_var_[q]);
      b.row0 = num_constraints();
      g_lower.push_back(piece.lower);
      g_upper.push_back(piece.upper);
      constraint_scale_hint.push_back(0.0);
      con_names_.push_back(b.name);
      endpoint_blocks_.push_back(std::move(b));
    }
  }
  for (const auto& l : problem_.linkages()) {
    const int a = problem_.phase_index(l.from), c = problem_.phase_index(l.to);
    Block b;
    b.name = "link " + l.from + " -> " + l.to + " '" + l.name + "'";
    b.fn = l.make(phases_[a].nx, phases_[c].nx, np);
    for (int r = 0; r < phases_[a].nx; ++r) b.zmap.push_back(last(a) + r);
    b.zmap.push_back(phases_[a].tfv);
    for (int r = 0; r < phases_[c].nx; ++r) b.zmap.push_back(first(c) + r);
    b.zmap.push_back(phases_[c].t0v);
    for (int q = 0; q < np; ++q) b.zmap.push_back(param_var_[q]);
    b.row0 = num_constraints();
    if (static_cast<int>(l.lower.size()) != l.outputs || static_cast<int>(l.upper.size()) != l.outputs)
      throw InputError(b.name + ": bounds do not have one value per output");
    for (int k = 0; k < l.outputs; ++k) {
      g_lower.push_back(l.lower[k]);
      g_upper.push_back(l.upper[k]);
      constraint_scale_hint.push_back(0.0);
      con_names_.push_back(b.name + "[" + std::to_string(k) + "]");
    }
    endpoint_blocks_.push_back(std::move(b));
  }
  const EndpointLayout layout = problem_.endpoint_layout();
  const EndpointFunction obj = problem_.objective().make(problem_, layout);
  if (obj.fn) {
    std::vector<int> endpoint_vars;  // the layout's entries as NLP variables
    for (int ip = 0; ip < problem_.num_phases(); ++ip) {
      for (int r = 0; r < phases_[ip].nx; ++r) endpoint_vars.push_back(first(ip) + r);
      endpoint_vars.push_back(phases_[ip].t0v);
      for (int r = 0; r < phases_[ip].nx; ++r) endpoint_vars.push_back(last(ip) + r);
      endpoint_vars.push_back(phases_[ip].tfv);
    }
    for (int q = 0; q < np; ++q) endpoint_vars.push_back(param_var_[q]);
    Block b;
    b.name = "objective";
    b.fn = obj.fn;
    for (const int k : obj.inputs) b.zmap.push_back(endpoint_vars.at(k));
    objective_block_ = static_cast<int>(endpoint_blocks_.size());
    endpoint_blocks_.push_back(std::move(b));
  }
}

int CollocationNlp::jac_index(int row, int col) {
  auto [it, inserted] = jac_map_.try_emplace({row, col}, static_cast<int>(jac_rows.size()));
  if (inserted) {
    jac_rows.push_back(row);
    jac_cols.push_back(col);
  }
  return it->second;
}

int CollocationNlp::hess_index(int a, int b) {
  const int r = std::max(a, b), c = std::min(a, b);
  auto [it, inserted] = hess_map_.try_emplace({r, c}, static_cast<int>(hess_rows.size()));
  if (inserted) {
    hess_rows.push_back(r);
    hess_cols.push_back(c);
  }
  return it->second;
}

void CollocationNlp::finish_structure() {
  for (auto& pd : phases_) {
    const int np = pd.np;
    // Parameters are variables after every phase: only now are their indices known.
    for (int s = 0; s < pd.S; ++s)
      for (int q = 0; q < np; ++q) pd.seg_vars[s][pd.lp(q)] = param_var_[q];
    // Defect rows: all nodes, node controls, this defect's collocation controls, times, p.
    std::vector<std::vector<bool>> uses(pd.ndef, std::vector<bool>(pd.nv, true));
    for (int j = 0; j < pd.ndef; ++j)
      for (int c : scheme_.colloc)
        if (scheme_.E(j, c) == 0.0)
          for (int r = 0; r < pd.nu; ++r) uses[j][pd.lu(c, r)] = false;
    pd.defect_jidx.assign(pd.S, std::vector<int>(pd.ndef * pd.nx * pd.nv, -1));
    pd.defect_first.clear();
    pd.defect_pattern.clear();
    pd.cpath_jidx.assign(pd.S, std::vector<int>(pd.nc * pd.npath * pd.nv, -1));
    for (int s = 0; s < pd.S; ++s) {
      const auto& sv = pd.seg_vars[s];
      for (int j = 0; j < pd.ndef; ++j)
        for (int r = 0; r < pd.nx; ++r) {
          const int row = pd.defect_row0 + (s * pd.ndef + j) * pd.nx + r;
          for (int a = 0; a < pd.nv; ++a)
            if (uses[j][a]) pd.defect_jidx[s][(j * pd.nx + r) * pd.nv + a] = jac_index(row, sv[a]);
        }
      if (s == 0)
        for (int e = 0; e < pd.ndef * pd.nx * pd.nv; ++e)
          if (pd.defect_jidx[0][e] >= 0) pd.defect_pattern.push_back(e);
      const std::vector<int>& idx = pd.defect_jidx[s];
      const int first = pd.defect_pattern.empty() ? -1 : idx[pd.defect_pattern[0]];
      bool consecutive = true;
      for (size_t k = 0; k < pd.defect_pattern.size() && consecutive; ++k)
        consecutive = idx[pd.defect_pattern[k]] == first + static_cast<int>(k);
      pd.defect_first.push_back(consecutive ? first : -1);
      for (int ci = 0; ci < pd.nc; ++ci) {
        const int c = scheme_.colloc[ci];
        const int k = s * (pd.P - 1) + c;
        for (int i = 0; i < pd.npath; ++i) {
          const int row = pd.path_row0 + k * pd.npath + i;
          for (int a = 0; a < pd.nv; ++a) {
            const bool other_colloc_u = a >= pd.lu(0, 0) && a < pd.lt0() &&
                                        !scheme_.is_node[(a - pd.lu(0, 0)) / std::max(pd.nu, 1)] &&
                                        (a - pd.lu(0, 0)) / std::max(pd.nu, 1) != c;
            if (!other_colloc_u) pd.cpath_jidx[s][(ci * pd.npath + i) * pd.nv + a] = jac_index(row, sv[a]);
          }
        }
      }
    }
    // Hessian entries of the segment blocks: which (row, col) only one segment adds to (own).
    auto key = [](int a, int b) { return std::pair{std::max(a, b), std::min(a, b)}; };
    std::unordered_map<std::pair<int, int>, int, PairHash> touched_by;  // -> its one segment, or -1
    for (int s = 0; s < pd.S; ++s)
      for (int a = 0; a < pd.nv; ++a)
        for (int b = 0; b <= a; ++b) {
          const auto [it, first] = touched_by.try_emplace(key(pd.seg_vars[s][a], pd.seg_vars[s][b]), s);
          if (!first && it->second != s) it->second = -1;
        }
    // Per segment, its own entries first (numbered consecutively when new), then the shared ones,
    // column by column of the lower triangle: the order of the block Hs in memory (column-major),
    // so that the own run's copy reads Hs in sequence instead of a column stride apart.
    pd.seg_hown.assign(pd.S, {});
    pd.seg_hshared.assign(pd.S, {});
    pd.seg_own_run.assign(pd.S, {});
    pd.own_patterns.clear();
    for (int s = 0; s < pd.S; ++s) {
      const auto& sv = pd.seg_vars[s];
      std::vector<int> at;
      int first = -1;
      for (int b = 0; b < pd.nv; ++b)
        for (int a = b; a < pd.nv; ++a) {
          if (touched_by.at(key(sv[a], sv[b])) != s) continue;
          const int next = static_cast<int>(hess_rows.size());
          const int entry = hess_index(sv[a], sv[b]);
          if (entry == next && (first < 0 || entry == first + static_cast<int>(at.size()))) {
            if (first < 0) first = entry;
            at.push_back(a + b * pd.nv);
          } else {
            pd.seg_hown[s].push_back({a + b * pd.nv, entry});
          }
        }
      for (int b = 0; b < pd.nv; ++b)
        for (int a = b; a < pd.nv; ++a)
          if (touched_by.at(key(sv[a], sv[b])) != s)
            pd.seg_hshared[s].push_back({a + b * pd.nv, hess_index(sv[a], sv[b])});
      if (at.empty()) continue;
      std::vector<PhaseData::Span> spans;
      for (const int a : at)
        if (!spans.empty() && spans.back().at + spans.back().n == a)
          ++spans.back().n;
        else
          spans.push_back({a, 1});
      if (pd.own_patterns.empty() || pd.own_patterns.back() != spans)
        pd.own_patterns.push_back(std::move(spans));
      pd.seg_own_run[s] = {static_cast<int>(pd.own_patterns.size()) - 1, first, static_cast<int>(at.size())};
    }
    pd.seg_shared_values.assign(pd.S, {});
    for (int s = 0; s < pd.S; ++s) pd.seg_shared_values[s].resize(pd.seg_hshared[s].size());
    // Node points: path constraints on [X, U, t0, tf, p].
    pd.npath_jidx.assign(pd.npts, {});
    pd.point_hidx.assign(pd.npts, {});
    for (int k = 0; k < pd.npts; ++k) {
      if (pd.xvar[k] < 0 || pd.npath == 0) continue;
      auto& pv = pd.point_vars[k];
      for (int r = 0; r < pd.nx; ++r) pv.push_back(pd.xvar[k] + r);
      for (int r = 0; r < pd.nu; ++r) pv.push_back(pd.uvar[k] + r);
      pv.push_back(pd.t0v);
      pv.push_back(pd.tfv);
      for (int q = 0; q < np; ++q) pv.push_back(param_var_[q]);
      const int w = static_cast<int>(pv.size());
      pd.npath_jidx[k].resize(pd.npath * w);
      for (int i = 0; i < pd.npath; ++i)
        for (int a = 0; a < w; ++a)
          pd.npath_jidx[k][i * w + a] = jac_index(pd.path_row0 + k * pd.npath + i, pv[a]);
      pd.point_hidx[k].assign(w * w, -1);
      for (int a = 0; a < w; ++a)
        for (int b = 0; b <= a; ++b) pd.point_hidx[k][a * w + b] = hess_index(pv[a], pv[b]);
    }
  }
  for (auto& b : endpoint_blocks_) {
    const int n = b.fn->inputs(), m = b.fn->outputs();
    if (static_cast<int>(b.zmap.size()) != n) throw std::logic_error(b.name + ": input map size mismatch");
    if (b.row0 >= 0) {
      b.jidx.resize(m * n);
      for (int k = 0; k < m; ++k)
        for (int a = 0; a < n; ++a) b.jidx[k * n + a] = jac_index(b.row0 + k, b.zmap[a]);
    }
    b.hidx.assign(n * n, -1);
    for (int a = 0; a < n; ++a)
      for (int c = 0; c <= a; ++c) b.hidx[a * n + c] = hess_index(b.zmap[a], b.zmap[c]);
  }
  // A segment's defect block and its own run of Hessian entries are assigned, not added: the
  // segment is the first to write them in a pass, because of the order of evaluation, which
  // this relies on. No other block has defect rows. The own runs' entries were created by their
  // segment, so only what is evaluated after it adds to them: the same phase's node path
  // constraints (after its segments), later phases (through the parameters) and the endpoint
  // blocks (last). Everything else is zeroed first: these ranges.
  auto added_ranges = [](int size, const std::vector<std::pair<int, int>>& assigned) {
    std::vector<char> mark(size, 0);
    for (const auto& [first, end] : assigned) std::fill(mark.begin() + first, mark.begin() + end, 1);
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
  };
  std::vector<std::pair<int, int>> jac_assigned, hess_assigned;
  for (const PhaseData& pd : phases_)
    for (int s = 0; s < pd.S; ++s) {
      if (pd.defect_first[s] >= 0)
        jac_assigned.push_back(
            {pd.defect_first[s], pd.defect_first[s] + static_cast<int>(pd.defect_pattern.size())});
      if (const auto& run = pd.seg_own_run[s]; run.pattern >= 0)
        hess_assigned.push_back({run.first, run.first + run.count});
    }
  jac_added_ = added_ranges(jacobian_nonzeros(), jac_assigned);
  hess_added_ = added_ranges(hessian_nonzeros(), hess_assigned);
  jac_map_.clear();
  hess_map_.clear();
}

// ---------------------------------------------------------------------------------------------
// Evaluation

void CollocationNlp::eval_phase(int ip, const double* x, int level, double* g, double* jac, double* obj_grad,
                                double* obj, double sigma, const double* lambda, double* hess) {
  PhaseData& pd = phases_[ip];
  const CollocationScheme& sc = scheme_;
  const int nx = pd.nx, nu = pd.nu, np = pd.np, m = pd.m, nv = pd.nv;
  const double sign = problem_.objective_sign();
  const double t0 = x[pd.t0v], tf = x[pd.tfv];
  std::vector<SmoothFunctionPtr> pieces{pd.dyn};
  for (const auto& p : pd.path) pieces.push_back(p.fn);
  if (pd.integrand) pieces.push_back(pd.integrand);
  const int Lrow = pd.integrand ? nx + pd.npath : -1;

  auto fill_z = [&](const double* xs, int k, double* z) {
    for (int r = 0; r < nx; ++r) z[r] = xs[r];
    for (int r = 0; r < nu; ++r) z[nx + r] = x[pd.uvar[k] + r];
    for (int q = 0; q < np; ++q) z[nx + nu + q] = x[param_var_[q]];
    z[m - 1] = t0 + pd.tau[k] * (tf - t0);
  };

  // The per-point evaluations (all the AD work) are independent given the node values, so they
  // run in two parallel sweeps, nodes then collocation points, before the segments (below).
  // Node points, once each (adjacent segments share their end nodes).
  // With a back end that asks for the Hessian right after the Jacobian, the Jacobian's pass
  // computes the points' second derivatives too, so that the Hessian's pass reuses them.
  const int point_level = (level == 1 && hessian_with_jacobian_) ? 2 : level;
  PhaseData::PointEvals& evals = point_level == 0 ? pd.values_only : pd.with_derivatives;
  std::vector<PointEval>& node = evals.node;
  std::vector<PointEval>& col_all = evals.col;
  // (The same order only: a value or first derivative from a higher-order pass may differ from
  // the plain evaluation in the last bit, and results must not depend on the order of calls.)
  const bool reuse = evals.level == point_level && static_cast<int>(evals.x.size()) == num_variables() &&
                     std::equal(evals.x.begin(), evals.x.end(), x);
  if (!reuse) {
    evals.level = -1;  // until both sweeps below have finished
    if (point_level > 0) pd.chain_valid = false;
    node.resize(pd.npts);
    parallel_for(pd.npts, threads, [&](int k) {
      if (pd.xvar[k] < 0) return;
      thread_local std::vector<double> z;  // per thread, not an allocation per point
      z.resize(m);
      fill_z(x + pd.xvar[k], k, z.data());
      eval_point(pieces, m, pd.nq, z.data(), point_level, node[k]);
    });
    // Collocation points of every segment: state from the Hermite interpolant.
    col_all.resize(static_cast<size_t>(pd.S) * pd.nc);
    parallel_for(pd.S * pd.nc, threads, [&](int idx) {
      const int s = idx / pd.nc, ci = idx % pd.nc;
      const int base = s * (pd.P - 1);
      const double h = pd.seg_len[s] * (tf - t0);
      const int j = sc.colloc[ci];
      Eigen::VectorXd xc = Eigen::VectorXd::Zero(nx);
      for (int i = 0; i < pd.nn; ++i) {
        const int k = base + sc.nodes[i];
        xc += sc.A(ci, i) * Eigen::Map<const Eigen::VectorXd>(x + pd.xvar[k], nx) +
              h * sc.B(ci, i) * node[k].q.head(nx);
      }
      thread_local std::vector<double> z;
      z.resize(m);
      fill_z(xc.data(), base + j, z.data());
      eval_point(pieces, m, pd.nq, z.data(), point_level, col_all[idx]);
    });
    evals.x.assign(x, x + num_variables());
    evals.level = point_level;
  }

  for (int k = 0; k < pd.npts; ++k) {
    if (pd.xvar[k] < 0) continue;
    for (int i = 0; i < pd.npath; ++i) {
      const int row = pd.path_row0 + k * pd.npath + i;
      if (g) g[row] = node[k].q[nx + i];
      if (level >= 1 && jac) {
        const int w = static_cast<int>(pd.point_vars[k].size());
        // Scaled evaluations multiply as they write, instead of a pass over the values after.
        auto factor = [&](int c) {
          return row_scale_ ? row_scale_[row] * col_scale_[pd.point_vars[k][c]] : 1.0;
        };
        for (int a = 0; a < nx + nu; ++a)
          jac[pd.npath_jidx[k][i * w + a]] += node[k].G(nx + i, a) * factor(a);
        jac[pd.npath_jidx[k][i * w + nx + nu]] +=
            node[k].G(nx + i, m - 1) * (1 - pd.tau[k]) * factor(nx + nu);
        jac[pd.npath_jidx[k][i * w + nx + nu + 1]] +=
            node[k].G(nx + i, m - 1) * pd.tau[k] * factor(nx + nu + 1);
        for (int q = 0; q < np; ++q)
          jac[pd.npath_jidx[k][i * w + nx + nu + 2 + q]] +=
              node[k].G(nx + i, nx + nu + q) * factor(nx + nu + 2 + q);
      }
    }
  }

  // Per segment: Zp[j] = d z_j / d v (segment-local variables v) and GZ[j] = G_j Zp[j], the
  // derivative of point j's outputs, formed once per point and reused by every defect and path
  // constraint. A node's Zp is a selection, so its GZ is a scatter of G's columns; only the
  // collocation points (interpolated states) need matrix products. The Hessian terms use Zx (the
  // dense rows of a collocation point's Zp) and row vectors w^T G Zp formed from G^T w.
  // Segments run in parallel like the points: each writes its own constraint rows and Jacobian
  // entries, and leaves what it shares with others (objective, its gradient, Hessian entries) in
  // its own slot, summed below in segment order, so every thread count gives the same bits.
  std::vector<double>& seg_obj = pd.seg_obj;
  std::vector<Eigen::RowVectorXd>& seg_grad = pd.seg_grad;
  // With one thread a segment adds its share at once instead (the same sums in the same order).
  const bool direct = std::min(resolve_threads(threads), pd.S) <= 1;
  seg_obj.assign(pd.S, 0.0);
  if (level == 1 && obj_grad && pd.integrand) seg_grad.resize(direct ? 1 : pd.S);
  auto add_shared = [&](int s, int slot) {
    if (obj && pd.integrand) *obj += seg_obj[s];
    if (level == 1 && obj_grad && pd.integrand)
      for (int a = 0; a < nv; ++a) obj_grad[pd.seg_vars[s][a]] += sign * seg_grad[slot][a];
  };
  // Segment s's Hessian block Hs: with one thread all of it is added at once; with several, the
  // terms no other segment adds to by the thread that computed them (a sum of one term, so the
  // one-thread bits), the shared ones' values kept for the sum in segment order below.
  auto add_hessian_block = [&](int s, Eigen::MatrixXd& Hs, const Eigen::VectorXd& scale) {
    if (col_scale_)  // the lower triangle, which is what is read
      for (int b = 0; b < nv; ++b)
        for (int a = b; a < nv; ++a) Hs(a, b) *= scale[a] * scale[b];
    const double* H = Hs.data();
    if (const auto& run = pd.seg_own_run[s]; run.pattern >= 0) {
      double* out = hess + run.first;
      for (const auto& span : pd.own_patterns[run.pattern]) out = std::copy_n(H + span.at, span.n, out);
    }
    for (const auto& t : pd.seg_hown[s]) hess[t.entry] += H[t.at];
    if (direct) {
      for (const auto& t : pd.seg_hshared[s]) hess[t.entry] += H[t.at];
      return;
    }
    double* kept = pd.seg_shared_values[s].data();
    for (const auto& t : pd.seg_hshared[s]) *kept++ = H[t.at];
  };
  // Zx depends on x only: a Hessian right after a Jacobian at the same x reuses it.
  const bool chain_known = level == 2 && reuse && pd.chain_valid;
  if (level >= 1) pd.seg_Zx.resize(pd.S);
  parallel_for(pd.S, threads, [&](int s) {
    const int slot = direct ? 0 : s;
    thread_local Eigen::RowVectorXd dh, rr;
    thread_local Eigen::VectorXd omega, eta;
    thread_local RowMatrix Jd, W, C;
    thread_local Eigen::MatrixXd Hz;
    thread_local std::vector<double> hz_scratch;  // weighted_hessian's, for more than 16 inputs
    thread_local Eigen::VectorXd BF, EF;
    thread_local std::vector<Eigen::VectorXd> defect, alpha, wc;
    thread_local std::vector<RowMatrix> GZ;  // G_j Zp_j: the Jacobian pass's, and Zx's inputs
    thread_local Eigen::VectorXd gw;
    thread_local std::vector<const PointEval*> pe;
    const int base = s * (pd.P - 1);
    const double sigma_s = pd.seg_len[s];
    const double h = sigma_s * (tf - t0);
    const PointEval* col = col_all.data() + static_cast<size_t>(s) * pd.nc;
    auto point_eval = [&](int j) -> const PointEval& {
      if (sc.is_node[j]) return node[base + j];
      const int ci = static_cast<int>(std::find(sc.colloc.begin(), sc.colloc.end(), j) - sc.colloc.begin());
      return col[ci];
    };
    pe.resize(pd.P);
    for (int j = 0; j < pd.P; ++j) pe[j] = &point_eval(j);
    // Gathered once, for the blocks' scaling in cache before they are written.
    thread_local Eigen::VectorXd vscale;
    if (col_scale_ && level >= 1) {
      vscale.resize(nv);
      for (int a = 0; a < nv; ++a) vscale[a] = col_scale_[pd.seg_vars[s][a]];
    }

    // Values (only when asked for: the derivative passes do not need them).
    defect.resize(pd.ndef);
    for (int jd = 0; jd < pd.ndef && g; ++jd) {
      defect[jd].setZero(nx);
      for (int i = 0; i < pd.nn; ++i)
        defect[jd] += sc.D(jd, i) * Eigen::Map<const Eigen::VectorXd>(x + pd.xvar[base + sc.nodes[i]], nx);
      for (int j = 0; j < pd.P; ++j)
        if (sc.E(jd, j) != 0.0) defect[jd] += h * sc.E(jd, j) * pe[j]->q.head(nx);
      for (int r = 0; r < nx; ++r) g[pd.defect_row0 + (s * pd.ndef + jd) * nx + r] = defect[jd][r];
    }
    if (g)
      for (int ci = 0; ci < pd.nc; ++ci)
        for (int i = 0; i < pd.npath; ++i)
          g[pd.path_row0 + (base + sc.colloc[ci]) * pd.npath + i] = col[ci].q[nx + i];
    double Lsum = 0;
    if (pd.integrand)
      for (int j = 0; j < pd.P; ++j) Lsum += sc.quadrature[j] * pe[j]->q[Lrow];
    seg_obj[s] = sign * h * Lsum;
    if (level == 0) {
      if (direct) add_shared(s, slot);
      return;
    }

    std::vector<RowMatrix>& Zx_of = pd.seg_Zx[s];  // by collocation point
    Zx_of.resize(pd.nc);
    GZ.resize(pd.P);
    dh.setZero(nv);  // d h / d v
    dh[pd.lt0()] = -sigma_s;
    dh[pd.ltf()] = sigma_s;
    // The Hessian pass forms only Hs's lower triangle, which is all that is read. A term
    // e_c v^T + v e_c^T (a row and a column of Hs) is added by add_row_and_column: Hs is
    // column-major, so row c is strided, and the time rows' terms of every point of the segment
    // are summed into T0 and Tf first (the rows of t0 and tf) and added once.
    auto add_row_and_column = [&](Eigen::MatrixXd& H, int c, const double* v) {
      double* Hd = H.data();
      for (int b = 0; b < c; ++b) Hd[c + static_cast<size_t>(b) * nv] += v[b];
      double* col = Hd + static_cast<size_t>(c) * nv;
      col[c] += 2 * v[c];
      for (int a = c + 1; a < nv; ++a) col[a] += v[a];
    };
    // Point j's z = [x, u, p, t] in terms of the segment's variables v: x is a node's own state
    // (nodes) or the interpolant (collocation points, Zp's dense rows Zx); u and p select
    // contiguous columns; t = (1 - tau) t0 + tau tf. A selection is a block copy, not a product.
    struct Run {
      int z, v, n;  // z rows [z, z + n) select v columns [v, v + n)
    };
    auto runs_of = [&](int j, int node_index, Run* r) {
      int k = 0;
      if (node_index >= 0) r[k++] = {0, pd.lx(node_index, 0), nx};
      if (nu > 0) r[k++] = {nx, pd.lu(j, 0), nu};
      if (np > 0) r[k++] = {nx + nu, pd.lp(0), np};
      return k;
    };
    // Hs += P^T Hz P for P: the runs and the time row (weights 1 - tau, tau on t0, tf), the time
    // rows' part into T0 and Tf; blocks wholly above the diagonal are skipped (the lower triangle
    // is what is read).
    auto add_selected = [&](Eigen::MatrixXd& H, double* T0, double* Tf, const Eigen::MatrixXd& Hz,
                            const Run* r, int k, int j) {
      const double tk = pd.tau[base + j];
      const int t0c = pd.lt0(), tfc = pd.ltf(), zt = m - 1;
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
    };
    // Row-major M (rows x nv) += A Pr for Pr: the runs of rows >= nx and the time row (A: rows x m).
    auto add_rest_columns = [&](auto& M, const auto& A, const Run* r, int k, int j) {
      const double tk = pd.tau[base + j];
      for (int p = 0; p < k; ++p)
        if (r[p].z >= nx) M.middleCols(r[p].v, r[p].n) += A.middleCols(r[p].z, r[p].n);
      M.col(pd.lt0()) += (1 - tk) * A.col(m - 1);
      M.col(pd.ltf()) += tk * A.col(m - 1);
    };
    Run runs[3];
    for (int i = 0; i < pd.nn && !chain_known; ++i) {
      const int j = sc.nodes[i];
      RowMatrix& Gj = GZ[j];
      Gj.setZero(pd.nq, nv);
      const int k = runs_of(j, i, runs);
      for (int p = 0; p < k; ++p)
        Gj.middleCols(runs[p].v, runs[p].n) = pe[j]->G.middleCols(runs[p].z, runs[p].n);
      const double tk = pd.tau[base + j];
      Gj.col(pd.lt0()) += (1 - tk) * pe[j]->G.col(m - 1);
      Gj.col(pd.ltf()) += tk * pe[j]->G.col(m - 1);
    }
    for (int ci = 0; ci < pd.nc && !chain_known; ++ci) {
      const int j = sc.colloc[ci];
      RowMatrix& Z = Zx_of[ci];
      Z.setZero(nx, nv);
      BF.setZero(nx);
      for (int i = 0; i < pd.nn; ++i) {
        const int jn = sc.nodes[i];
        Z.block(0, pd.lx(i, 0), nx, nx).diagonal().array() += sc.A(ci, i);
        Z += (h * sc.B(ci, i)) * GZ[jn].topRows(nx);
        BF += sc.B(ci, i) * pe[jn]->q.head(nx);
      }
      Z.col(pd.lt0()) -= sigma_s * BF;  // Z += BF * dh
      Z.col(pd.ltf()) += sigma_s * BF;
      if (level == 2) continue;  // the Hessian needs Zx alone
      // GZ = G Zp: Zx is dense, the other rows of Zp select columns.
      GZ[j].resize(pd.nq, nv);
      kernels::row_combination(col[ci].G.data(), pd.nq, pd.nq, nx, Z.data(), nv, GZ[j].data());
      add_rest_columns(GZ[j], col[ci].G, runs, runs_of(j, -1, runs), j);
    }

    if (level == 1) {
      if (jac) {
        const int* pattern = pd.defect_pattern.data();
        const int* const pattern_end = pattern + pd.defect_pattern.size();
        double* out = pd.defect_first[s] >= 0 ? jac + pd.defect_first[s] : nullptr;
        for (int jd = 0; jd < pd.ndef; ++jd) {
          Jd.setZero(nx, nv);
          EF.setZero(nx);
          for (int i = 0; i < pd.nn; ++i) Jd.block(0, pd.lx(i, 0), nx, nx).diagonal().array() += sc.D(jd, i);
          for (int j = 0; j < pd.P; ++j) {
            if (sc.E(jd, j) == 0.0) continue;
            Jd += (h * sc.E(jd, j)) * GZ[j].topRows(nx);
            EF += sc.E(jd, j) * pe[j]->q.head(nx);
          }
          Jd.col(pd.lt0()) -= sigma_s * EF;
          Jd.col(pd.ltf()) += sigma_s * EF;
          if (row_scale_)
            for (int r = 0; r < nx; ++r) {
              const double rs = row_scale_[pd.defect_row0 + (s * pd.ndef + jd) * nx + r];
              for (int a = 0; a < nv; ++a) Jd(r, a) *= rs * vscale[a];
            }
          const double* d = Jd.data();  // row-major: the same order as the entries' positions
          if (out) {
            const int block = jd * nx * nv, next = block + nx * nv;
            for (; pattern != pattern_end && *pattern < next; ++pattern) *out++ = d[*pattern - block];
            continue;
          }
          const int* idx = pd.defect_jidx[s].data() + jd * nx * nv;
          for (int e = 0; e < nx * nv; ++e)
            if (idx[e] >= 0) jac[idx[e]] += d[e];
        }
        for (int ci = 0; ci < pd.nc; ++ci) {
          if (pd.npath == 0) break;
          const RowMatrix& GZc = GZ[sc.colloc[ci]];
          for (int i = 0; i < pd.npath; ++i) {
            const double rs =
                row_scale_ ? row_scale_[pd.path_row0 + (base + sc.colloc[ci]) * pd.npath + i] : 1.0;
            for (int a = 0; a < nv; ++a) {
              const int idx = pd.cpath_jidx[s][(ci * pd.npath + i) * nv + a];
              if (idx >= 0) jac[idx] += row_scale_ ? GZc(nx + i, a) * (rs * vscale[a]) : GZc(nx + i, a);
            }
          }
        }
      }
      if (obj_grad && pd.integrand) {
        Eigen::RowVectorXd& gL = seg_grad[slot];
        gL = Lsum * dh;
        for (int j = 0; j < pd.P; ++j) gL += (h * sc.quadrature[j]) * GZ[j].row(Lrow);
      }
      if (direct) add_shared(s, slot);
      return;
    }

    // level 2: Hessian of sum_j lambda_j^T d_j + lambda_path^T g_path(colloc) + sigma * integral.
    // Only Hs's lower triangle is read (add_hessian_block).
    alpha.resize(pd.P);  // multiplied by h
    for (int j = 0; j < pd.P; ++j) {
      alpha[j].setZero(pd.nq);
      for (int jd = 0; jd < pd.ndef; ++jd)
        if (sc.E(jd, j) != 0.0)
          alpha[j].head(nx) += sc.E(jd, j) * Eigen::Map<const Eigen::VectorXd>(
                                                 lambda + pd.defect_row0 + (s * pd.ndef + jd) * nx, nx);
      if (pd.integrand) alpha[j][Lrow] = sigma * sign * sc.quadrature[j];
    }
    thread_local Eigen::MatrixXd Hs;
    Hs.setZero(nv, nv);
    // T0, Tf: the rows of t0 and tf; rsum: the sum of the points' rr (below), whose term
    // dh^T rr + rr^T dh is a time row's too.
    thread_local Eigen::VectorXd T0, Tf, rsum;
    T0.setZero(nv);
    Tf.setZero(nv);
    rsum.setZero(nv);
    wc.resize(pd.nc);
    for (int ci = 0; ci < pd.nc; ++ci) {
      const int j = sc.colloc[ci];
      omega = h * alpha[j];
      for (int i = 0; i < pd.npath; ++i) omega[nx + i] += lambda[pd.path_row0 + (base + j) * pd.npath + i];
      wc[ci].noalias() = col[ci].G.leftCols(nx).transpose() * omega;
      weighted_hessian(col[ci], omega.data(), pd.nq, m, Hz, hz_scratch);
      // Hs += Zp^T Hz Zp with Zp = [Zx; Zr]: Zx (the state rows) is dense, Zr selects columns, so
      // Zx^T Hxx Zx is the one matrix product; the Zr terms are block additions.
      const RowMatrix& Zx = Zx_of[ci];
      W.resize(nx, nv);
      kernels::row_combination(Hz.data(), m, nx, nx, Zx.data(), nv, W.data());
      kernels::add_lower_xty(Zx.data(), W.data(), nx, nv, Hs.data());
      C.resize(m - nx, nv);  // Hrx Zx
      kernels::row_combination(Hz.data() + nx, m, m - nx, nx, Zx.data(), nv, C.data());
      const int k = runs_of(j, -1, runs);
      // Zr^T (Hrx Zx) and its transpose
      for (int p = 0; p < k; ++p)
        for (int i = 0; i < runs[p].n; ++i)
          add_row_and_column(Hs, runs[p].v + i, C.row(runs[p].z - nx + i).data());
      const double tk = pd.tau[base + j];
      T0 += (1 - tk) * C.row(m - 1 - nx).transpose();
      Tf += tk * C.row(m - 1 - nx).transpose();
      add_selected(Hs, T0.data(), Tf.data(), Hz, runs, k, j);  // Zr^T Hrr Zr
      // rr = alpha^T G Zp = (G^T alpha)^T [Zx; Zr]
      kernels::transposed_times(col[ci].G, alpha[j], gw);
      rr.resize(nv);
      kernels::row_combination(gw.data(), 1, 1, nx, Zx.data(), nv, rr.data());
      add_rest_columns(rr, gw.transpose(), runs, k, j);
      rsum += rr.transpose();
    }
    for (int i = 0; i < pd.nn; ++i) {
      const int j = sc.nodes[i];
      eta = alpha[j];
      for (int ci = 0; ci < pd.nc; ++ci) eta.head(nx) += sc.B(ci, i) * wc[ci];
      omega = h * eta;
      weighted_hessian(*pe[j], omega.data(), pd.nq, m, Hz, hz_scratch);
      const int k = runs_of(j, i, runs);
      add_selected(Hs, T0.data(), Tf.data(), Hz, runs, k, j);  // a node's Zp is a selection
      // rr = eta^T G Zp, a scatter of G^T eta
      kernels::transposed_times(pe[j]->G, eta, gw);
      for (int p = 0; p < k; ++p) rsum.segment(runs[p].v, runs[p].n) += gw.segment(runs[p].z, runs[p].n);
      rsum[pd.lt0()] += (1 - pd.tau[base + j]) * gw[m - 1];
      rsum[pd.ltf()] += pd.tau[base + j] * gw[m - 1];
    }
    T0 += dh[pd.lt0()] * rsum;
    Tf += dh[pd.ltf()] * rsum;
    add_row_and_column(Hs, pd.lt0(), T0.data());
    add_row_and_column(Hs, pd.ltf(), Tf.data());
    add_hessian_block(s, Hs, vscale);
    if (direct) add_shared(s, slot);
  });
  if (!direct)
    for (int s = 0; s < pd.S; ++s) {
      add_shared(s, s);
      if (level == 2)
        for (size_t k = 0; k < pd.seg_hshared[s].size(); ++k)
          hess[pd.seg_hshared[s][k].entry] += pd.seg_shared_values[s][k];
    }
  // Path constraints at the nodes: Pm^T (sum lambda_i H_i) Pm, Pm mapping [X U t0 tf p] -> z.
  // Added after the segments, which assign their own runs of the Hessian.
  std::vector<double> hz_scratch;  // weighted_hessian's, for more than 16 inputs
  if (level >= 2 && pd.npath > 0)
    for (int k = 0; k < pd.npts; ++k) {
      if (pd.xvar[k] < 0) continue;
      const int w = static_cast<int>(pd.point_vars[k].size());
      Eigen::MatrixXd Pm = Eigen::MatrixXd::Zero(m, w);
      for (int a = 0; a < nx + nu; ++a) Pm(a, a) = 1;
      for (int q = 0; q < np; ++q) Pm(nx + nu + q, nx + nu + 2 + q) = 1;
      Pm(m - 1, nx + nu) = 1 - pd.tau[k];
      Pm(m - 1, nx + nu + 1) = pd.tau[k];
      Eigen::VectorXd wq = Eigen::VectorXd::Zero(pd.nq);
      for (int i = 0; i < pd.npath; ++i) wq[nx + i] = lambda[pd.path_row0 + k * pd.npath + i];
      Eigen::MatrixXd Hz;
      weighted_hessian(node[k], wq.data(), pd.nq, m, Hz, hz_scratch);
      const Eigen::MatrixXd Hl = Pm.transpose() * Hz * Pm;
      const std::vector<int>& pv = pd.point_vars[k];
      for (int a = 0; a < w; ++a)
        for (int b = 0; b <= a; ++b)
          hess[pd.point_hidx[k][a * w + b]] +=
              col_scale_ ? Hl(a, b) * (col_scale_[pv[a]] * col_scale_[pv[b]]) : Hl(a, b);
    }
  if (level >= 1) pd.chain_valid = true;  // for the points evaluated at this x
}

void CollocationNlp::eval_endpoints(const double* x, int level, double* g, double* jac, double* obj_grad,
                                    double* obj, double sigma, const double* lambda, double* hess) {
  // With a back end that asks for the Hessian right after the Jacobian, the Jacobian's pass takes
  // the blocks' second derivatives too, as it does the points', and the Hessian's pass reuses
  // them: each block's derivative code then runs once an iteration instead of twice. That matters
  // more than its arithmetic: the lunar link's second derivatives take 5 us with their code and
  // data in cache and 30 us right after a factorisation has evicted them. (The Jacobian then always
  // comes from the second-order pass, so it does not depend on the order of calls.)
  const bool second_order = level == 2 || (level == 1 && hessian_with_jacobian_);
  thread_local std::vector<double> z, out, J;
  for (int bi = 0; bi < static_cast<int>(endpoint_blocks_.size()); ++bi) {
    Block& b = endpoint_blocks_[bi];
    const bool is_obj = bi == objective_block_;
    if (is_obj && !obj && !obj_grad && level < 2) continue;
    if (!is_obj && !g && !jac && level < 2) continue;
    const int n = b.fn->inputs(), m = b.fn->outputs(), np = b.fn->packed_size();
    z.resize(n);
    for (int a = 0; a < n; ++a) z[a] = x[b.zmap[a]];
    const double* o = nullptr;   // values
    const double* Jb = nullptr;  // row-major m x n
    if (level == 0) {
      out.resize(m);
      b.fn->value(z.data(), out.data());
      o = out.data();
    } else if (!second_order) {
      out.resize(m);
      J.resize(static_cast<size_t>(m) * n);
      b.fn->jacobian(z.data(), out.data(), J.data());
      o = out.data(), Jb = J.data();
    } else {
      if (!b.evaluated || b.at != z) {
        b.evaluated = false;
        b.out.resize(m);
        b.J.resize(static_cast<size_t>(m) * n);
        b.Hp.resize(static_cast<size_t>(m) * np);
        b.fn->hessians_packed(z.data(), b.out.data(), b.J.data(), b.Hp.data());
        b.at = z;
        b.evaluated = true;
      }
      o = b.out.data(), Jb = b.J.data();
    }
    const double sign = problem_.objective_sign();
    auto hfactor = [&](int a, int c) {
      return col_scale_ ? col_scale_[b.zmap[a]] * col_scale_[b.zmap[c]] : 1.0;
    };
    if (is_obj) {
      if (obj) *obj += sign * o[0];
      if (level == 1 && obj_grad)
        for (int a = 0; a < n; ++a) obj_grad[b.zmap[a]] += sign * Jb[a];
      if (level == 2)
        for (int a = 0, k = 0; a < n; ++a)
          for (int c = 0; c <= a; ++c, ++k) hess[b.hidx[a * n + c]] += sigma * sign * b.Hp[k] * hfactor(a, c);
      continue;
    }
    if (g)
      for (int k = 0; k < m; ++k) g[b.row0 + k] = o[k];
    if (level == 1 && jac)
      for (int k = 0; k < m; ++k)
        for (int a = 0; a < n; ++a)
          jac[b.jidx[k * n + a]] +=
              row_scale_ ? Jb[k * n + a] * (row_scale_[b.row0 + k] * col_scale_[b.zmap[a]]) : Jb[k * n + a];
    if (level == 2)
      for (int k = 0; k < m; ++k) {
        const double lk = lambda[b.row0 + k];
        if (lk == 0.0) continue;
        const double* Hk = b.Hp.data() + static_cast<size_t>(k) * np;
        for (int a = 0, e = 0; a < n; ++a)
          for (int c = 0; c <= a; ++c, ++e) hess[b.hidx[a * n + c]] += lk * Hk[e] * hfactor(a, c);
      }
  }
}

double CollocationNlp::objective(const double* x) {
  double f = 0;
  for (int ip = 0; ip < problem_.num_phases(); ++ip)
    if (phases_[ip].integrand) eval_phase(ip, x, 0, nullptr, nullptr, nullptr, &f, 0, nullptr, nullptr);
  eval_endpoints(x, 0, nullptr, nullptr, nullptr, &f, 0, nullptr, nullptr);
  return f;
}

void CollocationNlp::objective_gradient(const double* x, double* grad) {
  std::fill(grad, grad + num_variables(), 0.0);
  for (int ip = 0; ip < problem_.num_phases(); ++ip)
    if (phases_[ip].integrand) eval_phase(ip, x, 1, nullptr, nullptr, grad, nullptr, 0, nullptr, nullptr);
  eval_endpoints(x, 1, nullptr, nullptr, grad, nullptr, 0, nullptr, nullptr);
}

void CollocationNlp::constraints(const double* x, double* g) {
  for (int ip = 0; ip < problem_.num_phases(); ++ip)
    eval_phase(ip, x, 0, g, nullptr, nullptr, nullptr, 0, nullptr, nullptr);
  eval_endpoints(x, 0, g, nullptr, nullptr, nullptr, 0, nullptr, nullptr);
}

void CollocationNlp::jacobian(const double* x, double* values) {
  for (const auto& [first, end] : jac_added_) std::fill(values + first, values + end, 0.0);
  for (int ip = 0; ip < problem_.num_phases(); ++ip)
    eval_phase(ip, x, 1, nullptr, values, nullptr, nullptr, 0, nullptr, nullptr);
  eval_endpoints(x, 1, nullptr, values, nullptr, nullptr, 0, nullptr, nullptr);
}

void CollocationNlp::hessian(const double* x, double sigma, const double* lambda, double* values) {
  for (const auto& [first, end] : hess_added_) std::fill(values + first, values + end, 0.0);
  for (int ip = 0; ip < problem_.num_phases(); ++ip)
    eval_phase(ip, x, 2, nullptr, nullptr, nullptr, nullptr, sigma, lambda, values);
  eval_endpoints(x, 2, nullptr, nullptr, nullptr, nullptr, sigma, lambda, values);
}

namespace {
// The scale factors of one evaluation, cleared however it ends (an evaluation may throw).
class ScaleFactorsScope {
 public:
  ScaleFactorsScope(const double*& row, const double*& col, const double* row_scale, const double* col_scale)
      : row_(row), col_(col) {
    row_ = row_scale, col_ = col_scale;
  }
  ScaleFactorsScope(const ScaleFactorsScope&) = delete;
  ScaleFactorsScope& operator=(const ScaleFactorsScope&) = delete;
  ~ScaleFactorsScope() { row_ = col_ = nullptr; }

 private:
  const double*& row_;
  const double*& col_;
};
}  // namespace

bool CollocationNlp::scaled_jacobian(const double* x, const double* row_scale, const double* col_scale,
                                     double* values) {
  const ScaleFactorsScope scope(row_scale_, col_scale_, row_scale, col_scale);
  jacobian(x, values);
  return true;
}

bool CollocationNlp::scaled_hessian(const double* x, double sigma, const double* lambda,
                                    const double* col_scale, double* values) {
  const ScaleFactorsScope scope(row_scale_, col_scale_, nullptr, col_scale);
  hessian(x, sigma, lambda, values);
  return true;
}

// ---------------------------------------------------------------------------------------------

Trajectory CollocationNlp::trajectory(const double* x) const {
  Trajectory tr;
  for (int q = 0; q < static_cast<int>(param_var_.size()); ++q) tr.parameters.push_back(x[param_var_[q]]);
  for (int ip = 0; ip < problem_.num_phases(); ++ip) {
    const PhaseData& pd = phases_[ip];
    const Phase& ph = problem_.phase(ip);
    PhaseTrajectory pt;
    pt.name = ph.name();
    pt.state_names = ph.state_names();
    pt.control_names = ph.control_names();
    const double t0 = x[pd.t0v], tf = x[pd.tfv];
    std::vector<double> z(pd.m), f(pd.nx);
    auto eval_f = [&](const double* xs, int k) {
      for (int r = 0; r < pd.nx; ++r) z[r] = xs[r];
      for (int r = 0; r < pd.nu; ++r) z[pd.nx + r] = x[pd.uvar[k] + r];
      for (int q = 0; q < pd.np; ++q) z[pd.nx + pd.nu + q] = x[param_var_[q]];
      z[pd.m - 1] = t0 + pd.tau[k] * (tf - t0);
      pd.dyn->value(z.data(), f.data());
      return f;
    };
    pt.time.resize(pd.npts);
    pt.states.resize(pd.npts);
    pt.controls.resize(pd.npts);
    pt.derivatives.resize(pd.npts);
    for (int k = 0; k < pd.npts; ++k) {
      pt.time[k] = t0 + pd.tau[k] * (tf - t0);
      pt.controls[k].assign(x + pd.uvar[k], x + pd.uvar[k] + pd.nu);
      if (pd.xvar[k] >= 0) {
        pt.states[k].assign(x + pd.xvar[k], x + pd.xvar[k] + pd.nx);
        pt.derivatives[k] = eval_f(x + pd.xvar[k], k);
      }
    }
    for (int s = 0; s < pd.S; ++s) {
      const int base = s * (pd.P - 1);
      const double h = pd.seg_len[s] * (tf - t0);
      PhaseTrajectory::Segment seg;
      seg.first = base;
      seg.last = base + pd.P - 1;
      for (int i = 0; i < pd.nn; ++i) seg.nodes.push_back(base + scheme_.nodes[i]);
      for (int ci = 0; ci < pd.nc; ++ci) {
        const int k = base + scheme_.colloc[ci];
        std::vector<double> xc(pd.nx, 0.0);
        for (int i = 0; i < pd.nn; ++i) {
          const int kn = base + scheme_.nodes[i];
          for (int r = 0; r < pd.nx; ++r)
            xc[r] += scheme_.A(ci, i) * x[pd.xvar[kn] + r] + h * scheme_.B(ci, i) * pt.derivatives[kn][r];
        }
        pt.states[k] = xc;
        pt.derivatives[k] = eval_f(xc.data(), k);
      }
      pt.segments.push_back(seg);
    }
    tr.phases.push_back(std::move(pt));
  }
  return tr;
}

std::vector<int> CollocationNlp::segments() const {
  std::vector<int> r;
  for (const auto& pd : phases_) r.push_back(pd.S);
  return r;
}

void CollocationNlp::set_initial_point(const Trajectory& guess) {
  if (static_cast<int>(guess.phases.size()) != problem_.num_phases())
    throw InputError("the guess has " + std::to_string(guess.phases.size()) + " phases, the problem " +
                     std::to_string(problem_.num_phases()));
  for (int ip = 0; ip < problem_.num_phases(); ++ip) {
    const PhaseData& pd = phases_[ip];
    const PhaseTrajectory& gp = guess.phases[ip];
    const Phase& ph = problem_.phase(ip);
    if (!gp.name.empty() && gp.name != ph.name())
      throw InputError("the guess's phase " + std::to_string(ip) + " is '" + gp.name + "', the problem's '" +
                       ph.name() + "'");
    if (gp.state_names != ph.state_names() || gp.control_names != ph.control_names())
      throw InputError("the guess for phase '" + ph.name() + "' has other states or controls");
    const double t0 = gp.initial_time(), tf = gp.final_time();
    x0_[pd.t0v] = clip(t0, x_lower[pd.t0v], x_upper[pd.t0v]);
    x0_[pd.tfv] = clip(tf, x_lower[pd.tfv], x_upper[pd.tfv]);
    for (int k = 0; k < pd.npts; ++k) {
      const double t = t0 + pd.tau[k] * (tf - t0);
      if (pd.xvar[k] >= 0) {
        const auto xs = gp.state_at(t);
        for (int r = 0; r < pd.nx; ++r)
          x0_[pd.xvar[k] + r] = clip(xs[r], x_lower[pd.xvar[k] + r], x_upper[pd.xvar[k] + r]);
      }
      const auto us = gp.control_at(t);
      for (int r = 0; r < pd.nu; ++r)
        x0_[pd.uvar[k] + r] = clip(us[r], x_lower[pd.uvar[k] + r], x_upper[pd.uvar[k] + r]);
    }
  }
  for (size_t q = 0; q < param_var_.size() && q < guess.parameters.size(); ++q)
    x0_[param_var_[q]] = clip(guess.parameters[q], x_lower[param_var_[q]], x_upper[param_var_[q]]);
}

}  // namespace lobatto
