#include "framework/propagate.h"

#include <boost/numeric/odeint.hpp>

#include <algorithm>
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

void step(const Rhs& rhs, State& x, double ta, double tb, const PropagateOptions& o) {
  if (ta == tb) return;
  auto stepper = odeint::make_controlled(o.absolute_tolerance, o.relative_tolerance,
                                         odeint::runge_kutta_fehlberg78<State>());
  odeint::integrate_adaptive(stepper, std::cref(rhs), x, ta, tb, (tb - ta) / 20.0);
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
    step(rhs, xn, t, tn, options);
    if (stop) {
      const double e = stop(tn, xn);
      if ((e_prev < 0) != (e < 0)) {
        double lo = t, hi = tn;  // bisection on the event, re-integrating from t
        State xl = x;
        for (int it = 0; it < 60 && std::abs(hi - lo) > 1e-10 * std::max(1.0, std::abs(hi)); ++it) {
          const double mid = 0.5 * (lo + hi);
          State xm = x;
          step(rhs, xm, t, mid, options);
          if ((stop(mid, xm) < 0) == (e_prev < 0)) lo = mid, xl = xm;
          else hi = mid;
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
                                      const PropagateOptions& options) {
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
    // Segment by segment, so that the control interpolant of each segment is used on it alone.
    for (int k = 0; k + 1 < pt.size(); ++k) {
      const double ta = pt.time[k], tb = pt.time[k + 1];
      const double tm = 0.5 * (ta + tb);
      rhs.u = [&pt, tm](double t, const State&) {
        // Evaluate the control polynomial of the segment that contains this step.
        PhaseTrajectory::Segment const* seg = nullptr;
        for (const auto& s : pt.segments)
          if (tm >= pt.time[s.first] && tm <= pt.time[s.last]) { seg = &s; break; }
        if (!seg) return pt.control_at(t);
        std::vector<double> r(pt.controls[0].size(), 0.0);
        for (int i = seg->first; i <= seg->last; ++i) {
          double li = 1.0;
          for (int j = seg->first; j <= seg->last; ++j)
            if (j != i) li *= (t - pt.time[j]) / (pt.time[i] - pt.time[j]);
          for (size_t q = 0; q < r.size(); ++q) r[q] += li * pt.controls[i][q];
        }
        return r;
      };
      step(rhs, x, ta, tb, options);
      for (int r = 0; r < ph.num_states(); ++r)
        v.max_error[r] = std::max(v.max_error[r], std::abs(x[r] - pt.states[k + 1][r]));
    }
    v.final_error.resize(ph.num_states());
    for (int r = 0; r < ph.num_states(); ++r) v.final_error[r] = std::abs(x[r] - pt.states.back()[r]);
    out.push_back(std::move(v));
  }
  return out;
}

}  // namespace lobatto
