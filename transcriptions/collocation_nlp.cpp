#include "transcriptions/collocation_nlp.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "framework/errors.h"
#include "framework/parallel_for.h"
#include "transcriptions/internal/collocation_assembly.h"
#include "transcriptions/internal/collocation_structure.h"
#include "transcriptions/internal/control_rows.h"
#include "transcriptions/internal/endpoint_blocks.h"
#include "transcriptions/internal/evaluation_request.h"
#include "transcriptions/internal/invariants.h"
#include "transcriptions/internal/linear_function.h"
#include "transcriptions/internal/multiplier_places.h"
#include "transcriptions/internal/phase_layout.h"
#include "transcriptions/internal/point_evaluation.h"
#include "transcriptions/internal/segment_maths.h"

namespace lobatto {

using collocation::EndpointBlock;
using collocation::EvaluationRequest;
using collocation::Order;
using collocation::PhaseLayout;
using collocation::PointEvals;
using collocation::RowMatrix;

struct CollocationNlp::PhaseData {
  PhaseLayout layout;
  SmoothFunctionPtr dyn, integrand;
  std::vector<Phase::PointPiece> path, integrals;
  collocation::PointFunctions functions;
  collocation::PhaseStructure structure;
  // The last point evaluations at values only and with derivatives, kept apart so that a
  // constraint evaluation between a Jacobian and the Hessian at the same x (Ipopt's first
  // iteration has one) leaves the second derivatives in place.
  PointEvals values_only, with_derivatives;
  // Per segment (per thread with one), what the segments share: objective and its gradient, and
  // the Hessian's shared terms, added in segment order after the parallel sweep.
  std::vector<double> seg_obj;
  std::vector<Eigen::RowVectorXd> seg_grad;
  std::vector<std::vector<double>> seg_shared_values;
  // Per segment: its share h sum_j w_j g_i(z_j) of each integral constraint and (first order)
  // that share's gradient by its local variables, summed in segment order after the sweep.
  std::vector<std::vector<double>> seg_integrals;
  std::vector<RowMatrix> seg_integral_grad;
  // Per segment and collocation point: Zx = d x_c / d v, kept from a Jacobian's pass for the
  // Hessian's at the same x (chain_valid) instead of being formed twice.
  std::vector<std::vector<RowMatrix>> seg_Zx;
  bool chain_valid = false;

  PhaseData(const Phase& phase, const std::vector<const CollocationScheme*>& schemes, int np,
            int first_variable)
      : layout(phase, schemes, np, first_variable) {}
};

struct CollocationNlp::Workspaces {
  std::vector<collocation::PointWorkspace> points;      // per worker
  std::vector<collocation::SegmentWorkspace> segments;  // per worker
  collocation::EndpointWorkspace endpoints;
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

// A default guess value within [lo, hi]: the bound if fixed, else the fallback if inside, else
// the middle, else the finite bound nearest 0.
double pick(double lo, double hi, double fallback) {
  if (lo == hi) return lo;
  if (std::isfinite(fallback) && fallback >= lo && fallback <= hi) return fallback;
  if (std::isfinite(lo) && std::isfinite(hi)) return 0.5 * (lo + hi);
  if (std::isfinite(lo)) return std::max(lo, 0.0);
  if (std::isfinite(hi)) return std::min(hi, 0.0);
  return 0.0;
}

// Whether the ranges [first, end) lie in [0, size) and do not overlap.
[[maybe_unused]] bool disjoint_within(std::vector<std::pair<int, int>> ranges, int size) {
  std::sort(ranges.begin(), ranges.end());
  for (size_t k = 0; k < ranges.size(); ++k)
    if (ranges[k].first < 0 || ranges[k].second > size || ranges[k].first > ranges[k].second ||
        (k > 0 && ranges[k].first < ranges[k - 1].second))
      return false;
  return true;
}

}  // namespace

CollocationNlp::CollocationNlp(const Problem& problem, CollocationScheme scheme)
    : problem_(problem), scheme_(std::move(scheme)), workspaces_(std::make_unique<Workspaces>()) {
  build();
}

CollocationNlp::CollocationNlp(const Problem& problem, std::function<CollocationScheme(int)> scheme_of_degree,
                               int default_degree)
    : problem_(problem),
      scheme_(scheme_of_degree(default_degree)),
      scheme_of_degree_(std::move(scheme_of_degree)),
      workspaces_(std::make_unique<Workspaces>()) {
  build();
}

std::vector<const CollocationScheme*> CollocationNlp::segment_schemes(const Phase& ph) {
  const std::vector<int>& degrees = ph.segment_degrees();
  const int S = ph.num_segments();
  if (!scheme_of_degree_) {
    if (!degrees.empty())
      throw InputError("phase '" + ph.name() + "' gives segment degrees, which only a transcription of " +
                       "a degree per segment takes (radau); " + scheme_.name + " has a fixed degree");
    return std::vector<const CollocationScheme*>(S, &scheme_);
  }
  if (degrees.size() > 1 && static_cast<int>(degrees.size()) != S)
    throw InputError("phase '" + ph.name() + "' has " + std::to_string(S) + " segments and " +
                     std::to_string(degrees.size()) +
                     " segment degrees: give one degree, or one per segment");
  std::vector<const CollocationScheme*> r(S);
  for (int s = 0; s < S; ++s) {
    const int d = degrees.empty() ? scheme_.degree : degrees[degrees.size() == 1 ? 0 : s];
    auto it = schemes_by_degree_.find(d);
    if (it == schemes_by_degree_.end()) {
      if (d < 1 || d > kMaxRadauDegree)
        throw InputError("phase '" + ph.name() + "': segment " + std::to_string(s) + " has degree " +
                         std::to_string(d) + "; a degree is 1 to " + std::to_string(kMaxRadauDegree));
      it = schemes_by_degree_.emplace(d, scheme_of_degree_(d)).first;
    }
    r[s] = &it->second;
  }
  return r;
}

void CollocationNlp::build() {
  if (problem_.num_phases() == 0) throw InputError("the problem has no phases");
  phases_.reserve(problem_.num_phases());
  for (int ip = 0; ip < problem_.num_phases(); ++ip) add_phase(ip);
  for (const auto& par : problem_.parameters()) {
    param_var_.push_back(num_variables());
    x_lower.push_back(par.lower);
    x_upper.push_back(par.upper);
    x0_.push_back(clip(par.guess, par.lower, par.upper));
    variable_scale_hint.push_back(par.scale > 0 ? par.scale
                                                : magnitude_floor(std::abs(par.guess), par.lower, par.upper));
    var_names_.push_back("parameter " + par.name);
  }
  for (int ip = 0; ip < problem_.num_phases(); ++ip) add_phase_rows(ip);
  add_start_control_blocks();
  add_boundary_blocks();
  add_end_point_blocks();
  add_control_rows();
  add_link_blocks();
  add_objective_block();
  finish_structure();
  place_rows_and_variables();
}

void CollocationNlp::place_rows_and_variables() {
  con_places_.assign(num_constraints(), {});
  var_places_.assign(num_variables(), {});
  for (int ip = 0; ip < problem_.num_phases(); ++ip)
    collocation::place_phase_rows_and_variables(problem_.phase(ip), phases_[ip].layout, con_places_,
                                                var_places_);
  for (int j : control_rows_) con_places_[j].family = "control rows";
}

CollocationNlp::~CollocationNlp() = default;

// ---------------------------------------------------------------------------------------------
// Construction

void CollocationNlp::add_phase(int ip) {
  const Phase& ph = problem_.phase(ip);
  const int np = static_cast<int>(problem_.parameters().size());
  const int m = ph.num_states() + ph.num_controls() + np + 1;
  if (ph.num_states() == 0) throw InputError("phase '" + ph.name() + "' has no states");
  if (!ph.final_time_given())
    throw InputError("phase '" + ph.name() +
                     "' has no final time: call time(t0, tf) for fixed times, or "
                     "final_time(lower, upper[, guess]) (and initial_time(...) if it is not a fixed 0)");
  if (m > 24)
    throw InputError("phase '" + ph.name() + "': states + controls + parameters + 1 = " + std::to_string(m) +
                     " exceeds 24, the widest per-point derivative compiled");
  PhaseData& pd = phases_.emplace_back(ph, segment_schemes(ph), np, num_variables());
  PhaseLayout& L = pd.layout;
  pd.dyn = ph.dynamics(np);
  pd.path = ph.path_constraints(np);
  pd.integrand = ph.integrand(np);
  pd.integrals = ph.integral_constraints(np);
  L.npath = static_cast<int>(pd.path.size());
  L.nint = static_cast<int>(pd.integrals.size());
  pd.functions.pieces.push_back(pd.dyn);
  for (const auto& p : pd.path) pd.functions.pieces.push_back(p.fn);
  if (pd.integrand) pd.functions.pieces.push_back(pd.integrand);
  for (const auto& p : pd.integrals) pd.functions.pieces.push_back(p.fn);
  pd.functions.lrow = pd.integrand ? L.nx + L.npath : -1;
  pd.functions.irow = L.nx + L.npath + (pd.integrand ? 1 : 0);
  pd.functions.nq = pd.functions.irow + L.nint;

  // Bounds and names, in the layout's order of variables: per point [X if node][U], then t0, tf.
  const auto& xs = ph.state_specs();
  const auto& us = ph.control_specs();
  for (int k = 0; k < L.npts; ++k) {
    if (L.has_states(k))
      for (int r = 0; r < L.nx; ++r) {
        double lo = xs[r].lower, hi = xs[r].upper;
        if (k == 0) lo = ph.initial_lower()[r], hi = ph.initial_upper()[r];
        if (k == L.npts - 1) lo = ph.final_lower()[r], hi = ph.final_upper()[r];
        x_lower.push_back(lo);
        x_upper.push_back(hi);
        var_names_.push_back(ph.name() + ": " + xs[r].name + " at point " + std::to_string(k));
      }
    // A start that is not collocated (Radau) has the control polynomial's value there, tied by a
    // row (add_start_control_blocks); the bounds hold where the control is a variable of its own.
    const bool tied = k == 0 && !L.scheme(0).collocates_start;
    for (int r = 0; r < L.nu; ++r) {
      double lo = tied ? -kInf : us[r].lower, hi = tied ? kInf : us[r].upper;
      for (const auto& b : ph.control_end_bounds())  // Phase::initial_control / final_control
        if (b.control == us[r].name && ((!b.final && k == 0) || (b.final && k == L.npts - 1)))
          lo = std::max(lo, b.lower), hi = std::min(hi, b.upper);
      x_lower.push_back(lo);
      x_upper.push_back(hi);
      var_names_.push_back(ph.name() + ": " + us[r].name + " at point " + std::to_string(k));
    }
  }
  x_lower.push_back(ph.t0().lower);
  x_upper.push_back(ph.t0().upper);
  var_names_.push_back(ph.name() + ": initial time");
  x_lower.push_back(ph.tf().lower);
  x_upper.push_back(ph.tf().upper);
  var_names_.push_back(ph.name() + ": final time");
  if (num_variables() != L.tfv + 1)
    throw std::logic_error(ph.name() + ": the layout's variables do not add up");
  set_phase_initial_point(ip);
  set_phase_scale_hints(ip);
}

// The phase's guess sampled at its points, or without one a line between the boundary values
// (the middle of their bounds), controls at the middle of theirs.
void CollocationNlp::set_phase_initial_point(int ip) {
  const Phase& ph = problem_.phase(ip);
  const PhaseLayout& L = phases_[ip].layout;
  const auto& us = ph.control_specs();
  x0_.resize(num_variables());
  x0_[L.t0v] = clip(ph.t0_guess(), ph.t0().lower, ph.t0().upper);
  x0_[L.tfv] = clip(ph.tf_guess(), ph.tf().lower, ph.tf().upper);
  std::vector<double> xa(L.nx), xb(L.nx), ug(L.nu);
  for (int r = 0; r < L.nx; ++r) {
    xa[r] = pick(ph.initial_lower()[r], ph.initial_upper()[r], kFree);
    xb[r] = pick(ph.final_lower()[r], ph.final_upper()[r], xa[r]);
  }
  for (int r = 0; r < L.nu; ++r) ug[r] = pick(us[r].lower, us[r].upper, 0.0);
  const auto& guess = ph.guess();
  for (int k = 0; k < L.npts; ++k) {
    std::vector<double> xk(L.nx), uk(L.nu);
    if (guess) {
      const double tg = guess->initial_time() + L.tau[k] * (guess->final_time() - guess->initial_time());
      xk = guess->state_at(tg);
      uk = guess->control_at(tg);
    } else {
      for (int r = 0; r < L.nx; ++r) xk[r] = xa[r] + L.tau[k] * (xb[r] - xa[r]);
      uk = ug;
    }
    if (L.has_states(k))
      for (int r = 0; r < L.nx; ++r) {
        const int v = L.state_variable(k, r);
        x0_[v] = clip(xk[r], x_lower[v], x_upper[v]);
      }
    for (int r = 0; r < L.nu; ++r) {
      const int v = L.control_variable(k, r);
      x0_[v] = clip(uk[r], x_lower[v], x_upper[v]);
    }
  }
}

// One scale per state and control across the phase, so defects stay consistent.
void CollocationNlp::set_phase_scale_hints(int ip) {
  const Phase& ph = problem_.phase(ip);
  const PhaseLayout& L = phases_[ip].layout;
  const auto& xs = ph.state_specs();
  const auto& us = ph.control_specs();
  variable_scale_hint.resize(num_variables());
  for (int r = 0; r < L.nx; ++r) {
    double mx = 0;
    for (int k = 0; k < L.npts; ++k)
      if (L.has_states(k)) mx = std::max(mx, std::abs(x0_[L.state_variable(k, r)]));
    const double sc = xs[r].scale > 0 ? xs[r].scale : magnitude_floor(mx, xs[r].lower, xs[r].upper);
    for (int k = 0; k < L.npts; ++k)
      if (L.has_states(k)) variable_scale_hint[L.state_variable(k, r)] = sc;
  }
  for (int r = 0; r < L.nu; ++r) {
    double mx = 0;
    for (int k = 0; k < L.npts; ++k) mx = std::max(mx, std::abs(x0_[L.control_variable(k, r)]));
    const double sc = us[r].scale > 0 ? us[r].scale : magnitude_floor(mx, us[r].lower, us[r].upper);
    for (int k = 0; k < L.npts; ++k) variable_scale_hint[L.control_variable(k, r)] = sc;
  }
  const double ts = magnitude_floor(
      std::max({std::abs(x0_[L.t0v]), std::abs(x0_[L.tfv]), std::abs(x0_[L.tfv] - x0_[L.t0v])}), 0.0, 0.0);
  variable_scale_hint[L.t0v] = variable_scale_hint[L.tfv] = ts;
}

// The phase's defect rows (segment by segment), then its path rows (point by point).
void CollocationNlp::add_phase_rows(int ip) {
  PhaseData& pd = phases_[ip];
  PhaseLayout& L = pd.layout;
  const Phase& ph = problem_.phase(ip);
  L.defect_row0 = num_constraints();
  for (int s = 0; s < L.S; ++s)
    for (int j = 0; j < L.shape(s).ndef; ++j)
      for (int r = 0; r < L.nx; ++r) {
        g_lower.push_back(0.0);
        g_upper.push_back(0.0);
        constraint_scale_hint.push_back(variable_scale_hint[L.state_variable(0, r)]);
        std::string name =
            ph.name() + ": defect of " + ph.state_specs()[r].name + " in segment " + std::to_string(s);
        if (L.shape(s).ndef > 1)
          name.append(1, '.').append(std::to_string(j));  // (GCC 12's -Wrestrict misfires on "." + s)
        con_names_.push_back(std::move(name));
      }
  L.path_row0 = num_constraints();
  for (int k = 0; k < L.npts; ++k)
    for (int i = 0; i < L.npath; ++i) {
      g_lower.push_back(pd.path[i].lower[0]);
      g_upper.push_back(pd.path[i].upper[0]);
      constraint_scale_hint.push_back(0.0);
      con_names_.push_back(ph.name() + ": path '" + pd.path[i].name + "' at point " + std::to_string(k) +
                           " (tau " + fmt(L.tau[k]) + ")");
    }
  L.integral_row0 = num_constraints();
  for (int i = 0; i < L.nint; ++i) {
    g_lower.push_back(pd.integrals[i].lower[0]);
    g_upper.push_back(pd.integrals[i].upper[0]);
    constraint_scale_hint.push_back(0.0);
    con_names_.push_back(ph.name() + ": integral '" + pd.integrals[i].name + "'");
  }
}

// A phase whose first segment does not collocate its start (Radau) has a control there that no
// defect reads: it is tied to the segment's control polynomial, so that it is the transcription's
// control at the start (as the start's path constraints see it; the bounds hold at the Radau points).
void CollocationNlp::add_start_control_blocks() {
  for (int ip = 0; ip < problem_.num_phases(); ++ip) {
    const Phase& ph = problem_.phase(ip);
    const PhaseLayout& L = phases_[ip].layout;
    const CollocationScheme& sc = L.scheme(0);
    if (sc.collocates_start || L.nu == 0) continue;
    std::vector<double> c(sc.points());
    c[0] = 1.0;
    for (int j = 1; j < sc.points(); ++j) c[j] = -sc.start_control[j];
    const auto fn = std::make_shared<const collocation::LinearFunction>(c);
    for (int r = 0; r < L.nu; ++r) {
      EndpointBlock b;
      b.name = ph.name() + ": control '" + ph.control_specs()[r].name +
               "' at the start (the first segment's polynomial)";
      b.fn = fn;
      b.linear = true;
      for (int j = 0; j < sc.points(); ++j) b.zmap.push_back(L.control_variable(L.point(0, j), r));
      add_row_block(std::move(b), 0.0, 0.0, variable_scale_hint[L.control_variable(0, r)]);
    }
  }
}

// A one-row endpoint block: its row, bounds, scale hint (0: automatic) and name.
void CollocationNlp::add_row_block(EndpointBlock b, double lower, double upper, double scale_hint) {
  b.row0 = num_constraints();
  g_lower.push_back(lower);
  g_upper.push_back(upper);
  constraint_scale_hint.push_back(scale_hint);
  con_names_.push_back(b.name);
  endpoint_blocks_.push_back(std::move(b));
}

void CollocationNlp::add_boundary_blocks() {
  const int np = static_cast<int>(problem_.parameters().size());
  for (int ip = 0; ip < problem_.num_phases(); ++ip) {
    const Phase& ph = problem_.phase(ip);
    const PhaseLayout& L = phases_[ip].layout;
    for (auto& piece : ph.boundary_constraints(np)) {
      EndpointBlock b;
      b.name = ph.name() + ": boundary '" + piece.name + "'";
      b.fn = piece.fn;
      if (piece.ends != Phase::Ends::final) {
        for (int r = 0; r < L.nx; ++r) b.zmap.push_back(L.state_variable(0, r));
        b.zmap.push_back(L.t0v);
      }
      if (piece.ends != Phase::Ends::initial) {
        for (int r = 0; r < L.nx; ++r) b.zmap.push_back(L.state_variable(L.npts - 1, r));
        b.zmap.push_back(L.tfv);
      }
      for (int q = 0; q < np; ++q) b.zmap.push_back(param_var_[q]);
      add_row_block(std::move(b), piece.lower, piece.upper);
    }
  }
}

// initial_point() and final_point(): a path function's z = [x, u, p, t] at the first or last point.
void CollocationNlp::add_end_point_blocks() {
  const int np = static_cast<int>(problem_.parameters().size());
  for (int ip = 0; ip < problem_.num_phases(); ++ip) {
    const Phase& ph = problem_.phase(ip);
    const PhaseLayout& L = phases_[ip].layout;
    for (auto& piece : ph.end_point_constraints(np)) {
      const bool final = piece.ends == Phase::Ends::final;
      const int k = final ? L.npts - 1 : 0;
      EndpointBlock b;
      b.name = ph.name() + ": " + (final ? "final" : "initial") + " point '" + piece.name + "'";
      b.fn = piece.fn;
      for (int r = 0; r < L.nx; ++r) b.zmap.push_back(L.state_variable(k, r));
      for (int r = 0; r < L.nu; ++r) b.zmap.push_back(L.control_variable(k, r));
      for (int q = 0; q < np; ++q) b.zmap.push_back(param_var_[q]);
      b.zmap.push_back(final ? L.tfv : L.t0v);
      add_row_block(std::move(b), piece.lower, piece.upper);
    }
  }
}

// Phase::control_rate and control_continuity: linear rows on the controls (and the times).
void CollocationNlp::add_control_rows() {
  for (int ip = 0; ip < problem_.num_phases(); ++ip)
    for (auto& row : collocation::control_rows(problem_.phase(ip), phases_[ip].layout)) {
      EndpointBlock b;
      b.name = row.name;
      b.fn = std::make_shared<const collocation::LinearFunction>(row.c);
      b.linear = true;
      b.zmap = row.vars;
      control_rows_.push_back(num_constraints());
      add_row_block(std::move(b), row.lower, row.upper);
    }
}

void CollocationNlp::add_link_blocks() {
  const int np = static_cast<int>(problem_.parameters().size());
  for (const auto& l : problem_.linkages()) {
    const PhaseLayout& a = phases_[problem_.phase_index(l.from)].layout;
    const PhaseLayout& c = phases_[problem_.phase_index(l.to)].layout;
    EndpointBlock b;
    b.name = "link " + l.from + " -> " + l.to + " '" + l.name + "'";
    b.fn = l.make(a.nx, c.nx, np);
    for (int r = 0; r < a.nx; ++r) b.zmap.push_back(a.state_variable(a.npts - 1, r));
    b.zmap.push_back(a.tfv);
    for (int r = 0; r < c.nx; ++r) b.zmap.push_back(c.state_variable(0, r));
    b.zmap.push_back(c.t0v);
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
  // Problem::link_controls: u_to(first) - u_from(last) = 0
  const auto difference = std::make_shared<const collocation::LinearFunction>(std::vector<double>{-1.0, 1.0});
  for (const auto& l : problem_.control_links()) {
    const PhaseLayout& a = phases_[problem_.phase_index(l.from)].layout;
    const PhaseLayout& c = phases_[problem_.phase_index(l.to)].layout;
    for (const auto& [ra, rc] : l.controls) {
      EndpointBlock b;
      b.name = "link " + l.from + " -> " + l.to + " control '" +
               problem_.phase(problem_.phase_index(l.to)).control_specs()[rc].name + "'";
      b.fn = difference;
      b.linear = true;
      b.zmap = {a.control_variable(a.npts - 1, ra), c.control_variable(0, rc)};
      add_row_block(std::move(b), 0.0, 0.0);
    }
  }
}

void CollocationNlp::add_objective_block() {
  const int np = static_cast<int>(problem_.parameters().size());
  const EndpointLayout layout = problem_.endpoint_layout();
  const EndpointFunction obj = problem_.objective().make(problem_, layout);
  if (!obj.fn) return;
  std::vector<int> endpoint_vars;  // the layout's entries as NLP variables
  for (const PhaseData& pd : phases_) {
    const PhaseLayout& L = pd.layout;
    for (int r = 0; r < L.nx; ++r) endpoint_vars.push_back(L.state_variable(0, r));
    endpoint_vars.push_back(L.t0v);
    for (int r = 0; r < L.nx; ++r) endpoint_vars.push_back(L.state_variable(L.npts - 1, r));
    endpoint_vars.push_back(L.tfv);
  }
  for (int q = 0; q < np; ++q) endpoint_vars.push_back(param_var_[q]);
  for (const PhaseData& pd : phases_)
    for (const int k : {0, pd.layout.npts - 1})
      for (int r = 0; r < pd.layout.nu; ++r) endpoint_vars.push_back(pd.layout.control_variable(k, r));
  EndpointBlock b;
  b.name = "objective";
  b.fn = obj.fn;
  for (const int k : obj.inputs) b.zmap.push_back(endpoint_vars.at(k));
  objective_block_ = static_cast<int>(endpoint_blocks_.size());
  endpoint_blocks_.push_back(std::move(b));
}

void CollocationNlp::finish_structure() {
  collocation::SparsityBuilder entries(jac_rows, jac_cols, hess_rows, hess_cols);
  for (PhaseData& pd : phases_) {
    pd.layout.set_parameters(param_var_);
    pd.structure = collocation::number_phase_entries(pd.layout, entries);
    pd.seg_shared_values.assign(pd.layout.S, {});
    for (int s = 0; s < pd.layout.S; ++s) pd.seg_shared_values[s].resize(pd.structure.seg_hshared[s].size());
  }
  for (auto& b : endpoint_blocks_) b.number_entries(entries);
  // A segment's defect block and its own run of Hessian entries are assigned, not added: the
  // segment is the first to write them in a pass, because of the order of evaluation, which
  // this relies on. No other block has defect rows. The own runs' entries were created by their
  // segment, so only what is evaluated after it adds to them: the same phase's node path
  // constraints (after its segments), later phases (through the parameters) and the endpoint
  // blocks (last). Everything else is zeroed first: these ranges.
  std::vector<std::pair<int, int>> jac_assigned, hess_assigned;
  for (const PhaseData& pd : phases_)
    for (int s = 0; s < pd.layout.S; ++s) {
      const auto& st = pd.structure;
      if (st.defect_first[s] >= 0)
        jac_assigned.push_back(
            {st.defect_first[s], st.defect_first[s] + static_cast<int>(st.defect_pattern(s).size())});
      if (const auto& run = st.seg_own_run[s]; run.pattern >= 0)
        hess_assigned.push_back({run.first, run.first + run.count});
    }
  LOBATTO_INVARIANT(disjoint_within(jac_assigned, jacobian_nonzeros()) &&
                        disjoint_within(hess_assigned, hessian_nonzeros()),
                    "the entries assigned by the segments are distinct, inside the structure");
  for (const PhaseData& pd : phases_)
    for (int s = 0; s < pd.layout.S; ++s)
      if (const auto& run = pd.structure.seg_own_run[s]; run.pattern >= 0) {
        int spanned = 0;
        for (const auto& span : pd.structure.own_patterns[run.pattern]) spanned += span.n;
        LOBATTO_INVARIANT(spanned == run.count, "a segment's own Hessian run is as long as its pattern");
      }
  jac_added_ = collocation::complement_ranges(jacobian_nonzeros(), jac_assigned);
  hess_added_ = collocation::complement_ranges(hessian_nonzeros(), hess_assigned);
}

// ---------------------------------------------------------------------------------------------
// Evaluation

void CollocationNlp::eval_phase(int ip, const EvaluationRequest& rq) {
  PhaseData& pd = phases_[ip];
  const PhaseLayout& L = pd.layout;
  const double* x = rq.x;
  // The per-point evaluations (all the AD work) are independent given the node values, so they
  // run in parallel sweeps before the segments. With a back end that asks for the Hessian right
  // after the Jacobian, the Jacobian's pass computes the points' second derivatives too, so that
  // the Hessian's pass reuses them.
  const int point_order = (rq.order == Order::first && hessian_with_jacobian_) ? 2 : rq.level();
  PointEvals& evals = point_order == 0 ? pd.values_only : pd.with_derivatives;
  const bool reused = collocation::evaluate_points(L, pd.functions, x, num_variables(), point_order, threads,
                                                   workspaces_->points, evals);
  if (!reused && point_order > 0) pd.chain_valid = false;
  collocation::write_node_path_rows(L, pd.structure, evals.node, rq);
  // Zx depends on x only: a Hessian right after a Jacobian at the same x reuses it.
  eval_segments(pd, evals, rq, rq.order == Order::second && reused && pd.chain_valid);
  // Added after the segments, which assign their own runs of the Hessian.
  if (rq.order == Order::second && L.npath > 0)
    collocation::add_node_path_hessian(L, pd.structure, pd.functions.nq, evals.node, rq);
  if (rq.order != Order::values) pd.chain_valid = true;  // for the points evaluated at this x
}

// Segment s's values and derivatives; its shares of the objective and its gradient in its own slot
// (slot 0 when the segments run in turn, `direct`), of the Hessian in its own kept values.
void CollocationNlp::eval_segment(PhaseData& pd, const PointEvals& evals, const EvaluationRequest& rq, int s,
                                  collocation::SegmentWorkspace& ws, bool direct, bool chain_known) {
  const PhaseLayout& L = pd.layout;
  const int slot = direct ? 0 : s;
  const double* x = rq.x;
  const double sign = problem_.objective_sign();
  const double t0 = x[L.t0v], tf = x[L.tfv];
  const double sigma_s = L.seg_len[s];
  const collocation::Segment seg{
      L, L.shape(s), L.scheme(s),         pd.functions,
      s, sigma_s,    sigma_s * (tf - t0), evals.col.data() + L.shape(s).first_collocation};
  seg.prepare(evals.node, ws);
  // Gathered once, for the blocks' scaling in cache before they are written.
  if (rq.col_scale && rq.order != Order::values)
    collocation::gather_segment_scale(L, s, rq.col_scale, ws.vscale);
  // Values only when asked for: the derivative passes do not need them.
  const double quadrature = collocation::segment_values(seg, x, rq.constraints, ws);
  pd.seg_obj[s] = sign * seg.h * quadrature;
  std::vector<double>& integrals = pd.seg_integrals[s];
  integrals.resize(L.nint);
  for (int i = 0; i < L.nint; ++i)
    integrals[i] = collocation::segment_quadrature(seg, pd.functions.irow + i, ws);  // h times it below
  if (rq.order == Order::values) {
    for (double& v : integrals) v *= seg.h;
    return;
  }
  if (!chain_known) collocation::segment_chain(seg, rq.order == Order::first, pd.seg_Zx[s], ws);
  if (rq.order == Order::second) {
    collocation::segment_hessian(seg, rq.sigma * sign, rq.lambda, pd.seg_Zx[s], ws);
    collocation::add_segment_hessian(L, pd.structure, s, ws.Hs, rq.col_scale, ws.vscale, direct, rq.hessian,
                                     pd.seg_shared_values[s]);
    return;
  }
  if (rq.jacobian) {
    collocation::DefectJacobianWriter writer(pd.structure, s, rq.jacobian);
    for (int jd = 0; jd < L.shape(s).ndef; ++jd)
      writer.write(L, jd, collocation::defect_jacobian(seg, jd, ws), rq.row_scale, ws.vscale);
    LOBATTO_INVARIANT(writer.complete(), "a segment assigns each of its defect entries once a pass");
    collocation::add_collocation_path_jacobian(L, pd.structure, s, ws.GZ, rq.row_scale, ws.vscale,
                                               rq.jacobian);
    RowMatrix& G = pd.seg_integral_grad[s];
    G.resize(L.nint, L.shape(s).nv);
    for (int i = 0; i < L.nint; ++i)
      collocation::quadrature_gradient(seg, pd.functions.irow + i, integrals[i], ws, G.row(i));
  }
  for (double& v : integrals) v *= seg.h;
  if (rq.objective_gradient && pd.integrand)
    collocation::integrand_gradient(seg, quadrature, ws, pd.seg_grad[slot]);
}

// Per segment: the values, the chain d q_j / d v through the interpolated collocation states, and
// from it the Jacobian blocks or the Hessian block (segment_maths.h), written as they are formed
// (collocation_assembly.h). Segments run in parallel like the points: each writes its own
// constraint rows and Jacobian entries, and leaves what it shares with others (objective, its
// gradient, Hessian entries) in its own slot, summed below in segment order, so every thread count
// gives the same bits. With one thread a segment adds its share at once instead (the same sums in
// the same order).
void CollocationNlp::eval_segments(PhaseData& pd, const PointEvals& evals, const EvaluationRequest& rq,
                                   bool chain_known) {
  const PhaseLayout& L = pd.layout;
  const double sign = problem_.objective_sign();
  const bool direct = std::min(resolve_threads(threads), L.S) <= 1;
  const bool gradient = rq.order == Order::first && rq.objective_gradient && pd.integrand;
  pd.seg_obj.assign(L.S, 0.0);
  if (gradient) pd.seg_grad.resize(direct ? 1 : L.S);
  auto add_shared = [&](int s, int slot) {
    if (rq.objective && pd.integrand) *rq.objective += pd.seg_obj[s];
    if (gradient)
      for (int a = 0; a < L.shape(s).nv; ++a)
        rq.objective_gradient[L.seg_vars[s][a]] += sign * pd.seg_grad[slot][a];
  };
  if (rq.order != Order::values) pd.seg_Zx.resize(L.S);
  pd.seg_integrals.resize(L.S);
  pd.seg_integral_grad.resize(L.S);
  auto& workspaces = workspaces_->segments;
  workspaces.resize(std::max<size_t>(workspaces.size(), resolve_threads(threads)));
  parallel_for_workers(L.S, threads, [&](int s, int worker) {
    eval_segment(pd, evals, rq, s, workspaces[worker], direct, chain_known);
    if (direct) add_shared(s, 0);
  });
  if (L.nint > 0) add_integral_rows(pd, rq);
  if (direct) return;
  for (int s = 0; s < L.S; ++s) {
    add_shared(s, s);
    if (rq.order == Order::second)
      for (size_t k = 0; k < pd.structure.seg_hshared[s].size(); ++k)
        rq.hessian[pd.structure.seg_hshared[s][k].entry] += pd.seg_shared_values[s][k];
  }
}

// The integral constraints' rows: the segments' shares, in segment order.
void CollocationNlp::add_integral_rows(PhaseData& pd, const EvaluationRequest& rq) {
  const PhaseLayout& L = pd.layout;
  if (rq.constraints)
    for (int i = 0; i < L.nint; ++i) {
      double sum = 0;
      for (int s = 0; s < L.S; ++s) sum += pd.seg_integrals[s][i];
      rq.constraints[L.integral_row(i)] = sum;
    }
  if (!rq.jacobian) return;
  for (int s = 0; s < L.S; ++s) {
    const int nv = L.shape(s).nv;
    const int* idx = pd.structure.integral_jidx[s].data();
    const RowMatrix& G = pd.seg_integral_grad[s];
    for (int i = 0; i < L.nint; ++i)
      for (int a = 0; a < nv; ++a)
        if (idx[i * nv + a] >= 0) rq.jacobian[idx[i * nv + a]] += G(i, a);
  }
  if (rq.row_scale)  // the sum scaled once, as the unscaled entry times its factors
    for (const auto& e : pd.structure.integral_entries)
      rq.jacobian[e.entry] *= rq.row_scale[e.row] * rq.col_scale[e.col];
}

void CollocationNlp::evaluate(const EvaluationRequest& rq) {
  LOBATTO_INVARIANT(rq.x && (rq.order == Order::second) == (rq.hessian != nullptr) &&
                        (rq.order != Order::second || rq.lambda) &&
                        (!rq.jacobian || rq.order == Order::first) && (!rq.row_scale || rq.col_scale),
                    "an evaluation request asks for one order and gives what it needs");
  for (int ip = 0; ip < problem_.num_phases(); ++ip)
    if (rq.constraints || rq.jacobian || rq.hessian || phases_[ip].integrand) eval_phase(ip, rq);
  // With a back end that asks for the Hessian right after the Jacobian, the Jacobian's pass takes
  // the blocks' second derivatives too, as it does the points', and the Hessian's pass reuses
  // them: each block's derivative code then runs once an iteration instead of twice, while its
  // code and data are still in cache. (The Jacobian then always comes from the second-order pass,
  // so it does not depend on the order of calls.)
  const bool second_order = rq.order == Order::second || (rq.order == Order::first && hessian_with_jacobian_);
  collocation::evaluate_endpoint_blocks(endpoint_blocks_, objective_block_, problem_.objective_sign(), rq.x,
                                        rq, second_order, workspaces_->endpoints);
}

double CollocationNlp::objective(const double* x) {
  double f = 0;
  evaluate({.x = x, .order = Order::values, .objective = &f});
  return f;
}

void CollocationNlp::objective_gradient(const double* x, double* grad) {
  std::fill(grad, grad + num_variables(), 0.0);
  evaluate({.x = x, .order = Order::first, .objective_gradient = grad});
}

void CollocationNlp::constraints(const double* x, double* g) {
  evaluate({.x = x, .order = Order::values, .constraints = g});
}

void CollocationNlp::jacobian(const double* x, double* values) {
  for (const auto& [first, end] : jac_added_) std::fill(values + first, values + end, 0.0);
  evaluate({.x = x, .order = Order::first, .jacobian = values});
}

void CollocationNlp::hessian(const double* x, double sigma, const double* lambda, double* values) {
  for (const auto& [first, end] : hess_added_) std::fill(values + first, values + end, 0.0);
  evaluate({.x = x, .order = Order::second, .sigma = sigma, .lambda = lambda, .hessian = values});
}

bool CollocationNlp::scaled_jacobian(const double* x, const double* row_scale, const double* col_scale,
                                     double* values) {
  for (const auto& [first, end] : jac_added_) std::fill(values + first, values + end, 0.0);
  evaluate(
      {.x = x, .order = Order::first, .jacobian = values, .row_scale = row_scale, .col_scale = col_scale});
  return true;
}

bool CollocationNlp::scaled_hessian(const double* x, double sigma, const double* lambda,
                                    const double* col_scale, double* values) {
  for (const auto& [first, end] : hess_added_) std::fill(values + first, values + end, 0.0);
  evaluate({.x = x,
            .order = Order::second,
            .sigma = sigma,
            .lambda = lambda,
            .hessian = values,
            .col_scale = col_scale});
  return true;
}

// ---------------------------------------------------------------------------------------------

Trajectory CollocationNlp::trajectory(const double* x) const {
  Trajectory tr;
  for (int q = 0; q < static_cast<int>(param_var_.size()); ++q) tr.parameters.push_back(x[param_var_[q]]);
  for (int ip = 0; ip < problem_.num_phases(); ++ip) {
    const PhaseData& data = phases_[ip];
    const PhaseLayout& pd = data.layout;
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
      data.dyn->value(z.data(), f.data());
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
      const int base = pd.first_point(s);
      const CollocationScheme& sc = pd.scheme(s);
      const double h = pd.seg_len[s] * (tf - t0);
      PhaseTrajectory::Segment seg;
      seg.first = base;
      seg.last = base + sc.points() - 1;
      seg.radau = !sc.collocates_start;
      for (const int node : sc.nodes) seg.nodes.push_back(base + node);
      for (size_t ci = 0; ci < sc.colloc.size(); ++ci) {
        const int k = base + sc.colloc[ci];
        std::vector<double> xc(pd.nx, 0.0);
        for (size_t i = 0; i < sc.nodes.size(); ++i) {
          const int kn = base + sc.nodes[i];
          for (int r = 0; r < pd.nx; ++r)
            xc[r] += sc.A(ci, i) * x[pd.xvar[kn] + r] + h * sc.B(ci, i) * pt.derivatives[kn][r];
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

namespace {

// The transformed adjoint of a Radau phase (docs/transcriptions.md): -lambda at each Radau point,
// sum_j D(j, 0) lambda_j at the phase's start.
std::vector<std::vector<double>> radau_costates(const PhaseLayout& L, const double* lambda) {
  std::vector<std::vector<double>> costates(L.npts, std::vector<double>(L.nx, 0.0));
  for (int s = 0; s < L.S; ++s)
    for (int jd = 0; jd < L.shape(s).ndef; ++jd)
      for (int r = 0; r < L.nx; ++r) costates[L.point(s, jd + 1)][r] = -lambda[L.defect_row(s, jd, r)];
  const CollocationScheme& first = L.scheme(0);
  for (int jd = 0; jd < L.shape(0).ndef; ++jd)
    for (int r = 0; r < L.nx; ++r) costates[0][r] += first.D(jd, 0) * lambda[L.defect_row(0, jd, r)];
  return costates;
}

struct CostateEstimate {
  double t;
  std::vector<double> value;
};

std::vector<double> lagrange_at(const std::vector<CostateEstimate>& e, double t, int nx) {
  for (size_t a = 1; a < e.size(); ++a)  // a segment of no length: its first estimate stands for all
    if (!(e[a].t != e[0].t)) return e[0].value;
  std::vector<double> v(nx, 0.0);
  for (size_t a = 0; a < e.size(); ++a) {
    double w = 1;
    for (size_t b = 0; b < e.size(); ++b)
      if (b != a) w *= (t - e[b].t) / (e[a].t - e[b].t);
    for (int r = 0; r < nx; ++r) v[r] += w * e[a].value[r];
  }
  return v;
}

// -lambda of each defect, at its collocation point's time (the trapezoid's: the segment's middle).
std::vector<std::vector<CostateEstimate>> defect_estimates(const PhaseLayout& L, const double* lambda,
                                                           const std::vector<double>& time) {
  std::vector<std::vector<CostateEstimate>> est(L.S);
  for (int s = 0; s < L.S; ++s) {
    const CollocationScheme& sc = L.scheme(s);
    const double ta = time[L.first_point(s)], tb = time[L.point(s, sc.points() - 1)];
    for (int jd = 0; jd < L.shape(s).ndef; ++jd) {
      CostateEstimate e;
      e.t = jd < static_cast<int>(sc.colloc.size()) ? time[L.point(s, sc.colloc[jd])] : 0.5 * (ta + tb);
      for (int r = 0; r < L.nx; ++r) e.value.push_back(-lambda[L.defect_row(s, jd, r)]);
      est[s].push_back(std::move(e));
    }
  }
  return est;
}

// The fixed schemes (docs/transcriptions.md): defect j of a segment is the quadrature-weighted
// residual of x' = f at its collocation point (the trapezoid's, over the whole segment, at its
// middle), so -lambda_j estimates the costate there. The nodes get the segment's interpolant of
// those estimates (averaged where two segments meet); with one estimate per segment, the
// piecewise-linear interpolant through the segments' middles.
std::vector<std::vector<double>> local_costates(const PhaseLayout& L, const double* lambda,
                                                const std::vector<double>& time) {
  const auto est = defect_estimates(L, lambda, time);
  std::vector<std::vector<double>> costates(L.npts, std::vector<double>(L.nx, 0.0));
  std::vector<bool> known(L.npts, false);
  bool one_each = true;
  for (int s = 0; s < L.S; ++s) {
    const CollocationScheme& sc = L.scheme(s);
    for (size_t jd = 0; jd < sc.colloc.size() && jd < est[s].size(); ++jd) {
      costates[L.point(s, sc.colloc[jd])] = est[s][jd].value;
      known[L.point(s, sc.colloc[jd])] = true;
    }
    one_each = one_each && est[s].size() == 1;
  }
  if (one_each) {
    std::vector<CostateEstimate> mids;
    for (const auto& e : est) mids.push_back(e[0]);
    for (int k = 0; k < L.npts; ++k) {
      if (known[k]) continue;
      size_t b = 1;
      while (b + 1 < mids.size() && mids[b].t < time[k]) ++b;
      costates[k] = mids.size() == 1 ? mids[0].value : lagrange_at({mids[b - 1], mids[b]}, time[k], L.nx);
    }
    return costates;
  }
  std::vector<int> sides(L.npts, 0);
  for (int s = 0; s < L.S; ++s)
    for (int j = 0; j < L.scheme(s).points(); ++j) {
      const int k = L.point(s, j);
      if (known[k]) continue;
      const std::vector<double> v = lagrange_at(est[s], time[k], L.nx);
      for (int r = 0; r < L.nx; ++r) costates[k][r] += v[r];
      ++sides[k];
    }
  for (int k = 0; k < L.npts; ++k)
    if (sides[k] > 1)
      for (double& v : costates[k]) v /= sides[k];
  return costates;
}

}  // namespace

void CollocationNlp::add_costates(const double* x, const double* lambda, Trajectory& tr) const {
  const double sign = problem_.objective_sign();
  for (int ip = 0; ip < problem_.num_phases(); ++ip) {
    const PhaseData& pd = phases_[ip];
    const PhaseLayout& L = pd.layout;
    PhaseTrajectory& pt = tr.phases.at(ip);
    if (pt.derivatives.size() != static_cast<size_t>(L.npts) || pt.time.size() != static_cast<size_t>(L.npts))
      continue;
    bool radau = true;
    for (int s = 0; s < L.S; ++s) radau = radau && !L.scheme(s).collocates_start;
    pt.costates = radau ? radau_costates(L, lambda) : local_costates(L, lambda, pt.time);
    // H = sign L + costates . f at each point
    pt.hamiltonian.assign(L.npts, 0.0);
    std::vector<double> z(L.m);
    // H = sign L + nu^T g + costates . f, nu the integral constraints' multipliers
    for (int k = 0; k < L.npts; ++k) {
      for (int r = 0; r < L.nx; ++r) pt.hamiltonian[k] += pt.costates[k][r] * pt.derivatives[k][r];
      if (!pd.integrand && L.nint == 0) continue;
      for (int r = 0; r < L.nx; ++r) z[r] = pt.states[k][r];
      for (int r = 0; r < L.nu; ++r) z[L.nx + r] = pt.controls[k][r];
      for (int q = 0; q < L.np; ++q) z[L.nx + L.nu + q] = x[param_var_[q]];
      z[L.m - 1] = pt.time[k];
      double value = 0;
      if (pd.integrand) {
        pd.integrand->value(z.data(), &value);
        pt.hamiltonian[k] += sign * value;
      }
      for (int i = 0; i < L.nint; ++i) {
        pd.integrals[i].fn->value(z.data(), &value);
        pt.hamiltonian[k] += lambda[L.integral_row(i)] * value;
      }
    }
  }
}

bool CollocationNlp::is_defect(int j) const {
  for (const auto& pd : phases_)
    if (j >= pd.layout.defect_row0 && j < pd.layout.path_row0) return true;
  return false;
}

std::vector<int> CollocationNlp::segments() const {
  std::vector<int> r;
  for (const auto& pd : phases_) r.push_back(pd.layout.S);
  return r;
}

// By names: each phase from the guess's phase of its name (or, unnamed, of its position), each
// state and control from the guess's of its name; what the guess does not have keeps the
// phase's own guess. So a solution of another mesh, or of a problem with other phases or states,
// starts a solve.
void CollocationNlp::set_initial_point(const Trajectory& guess) {
  int matched = 0;
  for (int ip = 0; ip < problem_.num_phases(); ++ip) {
    const PhaseTrajectory* gp = nullptr;
    for (size_t g = 0; g < guess.phases.size() && !gp; ++g)
      if (guess.phases[g].name == problem_.phase(ip).name() ||
          (guess.phases[g].name.empty() && static_cast<int>(g) == ip))
        gp = &guess.phases[g];
    if (!gp || gp->time.empty()) continue;
    ++matched;
    set_phase_from_guess(ip, *gp);
  }
  if (matched == 0) {
    std::string have, want;
    for (const auto& g : guess.phases) have += (have.empty() ? "'" : ", '") + g.name + "'";
    for (int ip = 0; ip < problem_.num_phases(); ++ip)
      want += (want.empty() ? "'" : ", '") + problem_.phase(ip).name() + "'";
    throw InputError("the guess has phases " + (have.empty() ? std::string("none") : have) +
                     ", the problem " + want + ": none in common (a guess's phases are matched by name)");
  }
  for (size_t q = 0; q < param_var_.size() && q < guess.parameters.size(); ++q)
    x0_[param_var_[q]] = clip(guess.parameters[q], x_lower[param_var_[q]], x_upper[param_var_[q]]);
}

void CollocationNlp::set_phase_from_guess(int ip, const PhaseTrajectory& gp) {
  const Phase& ph = problem_.phase(ip);
  const PhaseLayout& pd = phases_[ip].layout;
  std::vector<int> xs_of(pd.nx, -1), us_of(pd.nu, -1);
  for (int r = 0; r < pd.nx; ++r) xs_of[r] = gp.state_index(ph.state_names()[r]);
  for (int r = 0; r < pd.nu; ++r) us_of[r] = gp.control_index(ph.control_names()[r]);
  const double t0 = gp.initial_time(), tf = gp.final_time();
  x0_[pd.t0v] = clip(t0, x_lower[pd.t0v], x_upper[pd.t0v]);
  x0_[pd.tfv] = clip(tf, x_lower[pd.tfv], x_upper[pd.tfv]);
  const auto set = [this](int v, double value) { x0_[v] = clip(value, x_lower[v], x_upper[v]); };
  for (int k = 0; k < pd.npts; ++k) {
    const double t = t0 + pd.tau[k] * (tf - t0);
    if (pd.xvar[k] >= 0) {
      const auto xs = gp.state_at(t);
      for (int r = 0; r < pd.nx; ++r)
        if (xs_of[r] >= 0) set(pd.xvar[k] + r, xs[xs_of[r]]);
    }
    const auto us = gp.control_at(t);
    for (int r = 0; r < pd.nu; ++r)
      if (us_of[r] >= 0) set(pd.uvar[k] + r, us[us_of[r]]);
  }
}

}  // namespace lobatto
