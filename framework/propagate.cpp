#include "framework/propagate.h"

#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>

#include "framework/errors.h"

namespace lobatto {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

namespace {

struct Rhs {
  SmoothFunctionPtr f;
  int nx, nu, np;
  const std::vector<double>* p;
  std::function<std::vector<double>(double, const State&)> u;
  mutable std::vector<double> z;
  void operator()(const State& x, State& dx, double t) const {
    z.resize(nx + nu + np + 1);
    const auto uu = u(t, x);
    std::copy(x.begin(), x.end(), z.begin());
    std::copy(uu.begin(), uu.end(), z.begin() + nx);
    std::copy(p->begin(), p->end(), z.begin() + nx + nu);
    z.back() = t;
    dx.resize(nx);
    f->value(z.data(), dx.data());
  }
};

// Integrates x from ta to tb. Returns false (x then holds NaN) when the state stops being
// finite or the step count runs out, so that a badly resolved solution's dynamics (a
// near-parabolic orbit, a collision) cannot stall a verification.
bool step(const Rhs& rhs, State& x, double ta, double tb, const PropagateOptions& o) {
  if (ta == tb) return true;
  auto stepper = odeint::make_controlled(o.absolute_tolerance, o.relative_tolerance,
                                         odeint::runge_kutta_fehlberg78<State>());
  double t = ta, dt = (tb - ta) / 20.0;
  const double dir = tb > ta ? 1.0 : -1.0;
  for (int n = 0; dir * (tb - t) > 0; ++n) {
    if (dir * (t + dt - tb) > 0) dt = tb - t;
    bool finite = true;
    for (double v : x) finite = finite && std::isfinite(v);
    if (n >= o.max_steps || !finite) {
      std::fill(x.begin(), x.end(), std::nan(""));
      return false;
    }
    stepper.try_step(std::cref(rhs), x, t, dt);  // advances t and x on success, adapts dt always
  }
  return true;
}

const PhaseTrajectory::Segment* segment_of(const PhaseTrajectory& pt, double t) {
  for (const auto& s : pt.segments)
    if (t >= pt.time[s.first] && t <= pt.time[s.last]) return &s;
  return nullptr;
}

}  // namespace

PhaseTrajectory propagate(const Problem& problem, int ip, const std::vector<double>& parameters,
                          const std::vector<double>& x0, double t0, double t_max, const ControlLaw& control,
                          const StopEvent& stop, const PropagateOptions& options) {
  const Phase& ph = problem.phase(ip);
  const int np = static_cast<int>(parameters.size());
  Rhs rhs{ph.dynamics(np), ph.num_states(), ph.num_controls(), np, &parameters, control, {}};
  PhaseTrajectory tr;
  tr.name = ph.name();
  tr.state_names = ph.state_names();
  tr.control_names = ph.control_names();
  State x = x0;
  const int n = std::max(options.samples, 2);
  const double dt = (t_max - t0) / (n - 1);
  double t = t0;
  auto record = [&](double tt, const State& xx) {
    tr.time.push_back(tt);
    tr.states.push_back(xx);
    tr.controls.push_back(control(tt, xx));
  };
  record(t, x);
  double e_prev = stop ? stop(t, x) : 0.0;
  for (int k = 1; k < n; ++k) {
    const double tn = t0 + k * dt;
    State xn = x;
    if (!step(rhs, xn, t, tn, options)) return tr;  // the trajectory so far
    if (stop) {
      const double e = stop(tn, xn);
      if ((e_prev < 0) != (e < 0)) {
        double lo = t, hi = tn;  // bisection on the event, re-integrating from t
        State xl = x;
        for (int it = 0; it < 60 && std::abs(hi - lo) > 1e-10 * std::max(1.0, std::abs(hi)); ++it) {
          const double mid = 0.5 * (lo + hi);
          State xm = x;
          step(rhs, xm, t, mid, options);
          if ((stop(mid, xm) < 0) == (e_prev < 0))
            lo = mid, xl = xm;
          else
            hi = mid;
        }
        State xe = x;
        step(rhs, xe, t, hi, options);
        record(hi, xe);
        return tr;
      }
      e_prev = e;
    }
    x = xn;
    t = tn;
    record(t, x);
  }
  return tr;
}

std::vector<PhaseVerification> verify(const Problem& problem, const Trajectory& solution,
                                      const PropagateOptions& options,
                                      const std::vector<std::vector<double>>& output_times) {
  std::vector<PhaseVerification> out;
  const int np = static_cast<int>(solution.parameters.size());
  for (int ip = 0; ip < problem.num_phases(); ++ip) {
    const Phase& ph = problem.phase(ip);
    const PhaseTrajectory& pt = solution.phases.at(ip);
    Rhs rhs{ph.dynamics(np), ph.num_states(), ph.num_controls(), np, &solution.parameters, nullptr, {}};
    PhaseVerification v;
    v.phase = ph.name();
    v.states = ph.state_names();
    v.max_error.assign(ph.num_states(), 0.0);
    State x = pt.states[0];
    static const std::vector<double> kNone;
    const std::vector<double>& outputs =
        static_cast<size_t>(ip) < output_times.size() ? output_times[ip] : kNone;
    size_t next_output = 0;
    v.simulated_time.push_back(pt.time[0]);
    v.simulated_states.push_back(x);
    // Point by point, each step under the control polynomial of the segment that contains it.
    bool diverged = false;
    for (int k = 0; k + 1 < pt.size() && !diverged; ++k) {
      const double ta = pt.time[k], tb = pt.time[k + 1];
      const PhaseTrajectory::Segment* seg = segment_of(pt, 0.5 * (ta + tb));
      rhs.u = [&pt, seg](double t, const State&) { return seg ? pt.control_at(t, *seg) : pt.control_at(t); };
      while (next_output < outputs.size() && outputs[next_output] <= ta) ++next_output;
      double t = ta;
      for (; next_output < outputs.size() && outputs[next_output] < tb && !diverged; ++next_output) {
        diverged = !step(rhs, x, t, outputs[next_output], options);
        if (diverged) break;  // the simulation ends at its last finite state
        t = outputs[next_output];
        v.simulated_time.push_back(t);
        v.simulated_states.push_back(x);
      }
      if (diverged || !step(rhs, x, t, tb, options)) {  // diverged or stalled: the error is unbounded
        std::fill(v.max_error.begin(), v.max_error.end(), INFINITY);
        std::fill(x.begin(), x.end(), INFINITY);
        break;
      }
      v.simulated_time.push_back(tb);
      v.simulated_states.push_back(x);
      for (int r = 0; r < ph.num_states(); ++r)
        v.max_error[r] = std::max(v.max_error[r], std::abs(x[r] - pt.states[k + 1][r]));
    }
    v.final_error.resize(ph.num_states());
    for (int r = 0; r < ph.num_states(); ++r)
      v.final_error[r] = std::isfinite(x[r]) ? std::abs(x[r] - pt.states.back()[r]) : INFINITY;
    out.push_back(std::move(v));
  }
  return out;
}

std::vector<LinkVerification> verify_links(const Problem& problem, const Trajectory& solution,
                                           const std::vector<PhaseVerification>& verification) {
  std::vector<LinkVerification> out;
  const int np = static_cast<int>(solution.parameters.size());
  for (const Linkage& l : problem.linkages()) {
    const int a = problem.phase_index(l.from), b = problem.phase_index(l.to);
    const PhaseTrajectory &pa = solution.phases.at(a), &pb = solution.phases.at(b);
    LinkVerification v{l.name, l.from, l.to, INFINITY};
    const PhaseVerification* sim = nullptr;
    for (const auto& pv : verification)
      if (pv.phase == l.from) sim = &pv;
    if (sim && !sim->simulated_time.empty() && sim->simulated_time.back() == pa.time.back()) {
      const int nxa = problem.phase(a).num_states(), nxb = problem.phase(b).num_states();
      std::vector<double> z = sim->simulated_states.back();
      z.push_back(pa.time.back());
      z.insert(z.end(), pb.states.front().begin(), pb.states.front().end());
      z.push_back(pb.time.front());
      z.insert(z.end(), solution.parameters.begin(), solution.parameters.end());
      std::vector<double> g(l.outputs);
      l.make(nxa, nxb, np)->value(z.data(), g.data());
      v.violation = 0;
      for (int k = 0; k < l.outputs; ++k)
        v.violation = std::max({v.violation, l.lower[k] - g[k], g[k] - l.upper[k]});
      if (!std::isfinite(v.violation)) v.violation = INFINITY;
    }
    out.push_back(std::move(v));
  }
  return out;
}

std::vector<double> segment_errors(const Problem& problem, const Trajectory& solution, int ip,
                                   const PropagateOptions& options) {
  const Phase& ph = problem.phase(ip);
  const PhaseTrajectory& pt = solution.phases.at(ip);
  const int np = static_cast<int>(solution.parameters.size());
  Rhs rhs{ph.dynamics(np), ph.num_states(), ph.num_controls(), np, &solution.parameters, nullptr, {}};
  std::vector<double> scale(ph.num_states(), 1.0);
  for (const auto& x : pt.states)
    for (int r = 0; r < ph.num_states(); ++r) scale[r] = std::max(scale[r], 1.0 + std::abs(x[r]));
  std::vector<double> err;
  for (const auto& seg : pt.segments) {
    rhs.u = [&pt, &seg](double t, const State&) { return pt.control_at(t, seg); };
    State x = pt.states[seg.first];
    double e = 0;
    for (int k = seg.first; k < seg.last; ++k) {
      if (!step(rhs, x, pt.time[k], pt.time[k + 1], options)) {
        e = INFINITY;
        break;
      }
      for (int r = 0; r < ph.num_states(); ++r)
        e = std::max(e, std::abs(x[r] - pt.states[k + 1][r]) / scale[r]);
    }
    err.push_back(e);
  }
  return err;
}

}  // namespace lobatto
