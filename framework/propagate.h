// Re-integration of a phase's dynamics with an adaptive, error-controlled integrator
// (Boost.Odeint, Runge-Kutta-Fehlberg 7(8)): initial guesses by propagation, and verification
// of a solution under its own control interpolant.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "framework/problem.h"
#include "framework/trajectory.h"

namespace lobatto {

struct PropagateOptions {
  double relative_tolerance = 1e-11;
  double absolute_tolerance = 1e-12;
  int samples = 200;       // points written into the trajectory
  int max_steps = 200000;  // per interval between two points; beyond it the result is NaN
};

using ControlLaw = std::function<std::vector<double>(double t, const std::vector<double>& x)>;
// Integration stops where the event changes sign (located to 1e-10 in time).
using StopEvent = std::function<double(double t, const std::vector<double>& x)>;

// Integrates phase `ip` of `problem` from (t0, x0) towards t_max under `control`.
PhaseTrajectory propagate(const Problem& problem, int ip, const std::vector<double>& parameters,
                          const std::vector<double>& x0, double t0, double t_max, const ControlLaw& control,
                          const StopEvent& stop = nullptr, const PropagateOptions& options = {});

struct PhaseVerification {
  std::string phase;
  std::vector<std::string> states;
  std::vector<double> max_error;    // over the solution's points
  std::vector<double> final_error;  // at the phase end
  // The re-integration itself (the simulated trajectory): at the solution's points and at
  // every output time asked for.
  std::vector<double> simulated_time;
  std::vector<std::vector<double>> simulated_states;
};

// Re-integrates each phase from its initial state under the solution's control interpolant,
// recording the simulated states at the points and at output_times[phase] (e.g. the dense
// output's times; none when empty).
std::vector<PhaseVerification> verify(const Problem& problem, const Trajectory& solution,
                                      const PropagateOptions& options = {},
                                      const std::vector<std::vector<double>>& output_times = {});

// Each link evaluated with its `from` phase's re-integrated final state in place of the
// solution's, and `to`'s initial state (where its own re-integration starts): whether the
// junctions still hold when the phases are simulated rather than collocated.
struct LinkVerification {
  std::string name, from, to;
  double violation = 0;  // the largest violation of the link's bounds (infinite: `from` diverged)
};
std::vector<LinkVerification> verify_links(const Problem& problem, const Trajectory& solution,
                                           const std::vector<PhaseVerification>& verification);

// Local error of each segment of phase ip: re-integrated from the solution's state at the
// segment's start under the segment's own control polynomial, compared at its points; the
// largest |error| / (1 + max |x|) over states and points.
std::vector<double> segment_errors(const Problem& problem, const Trajectory& solution, int ip,
                                   const PropagateOptions& options = {});

}  // namespace lobatto
