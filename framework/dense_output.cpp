#include "framework/dense_output.h"

#include <algorithm>

namespace lobatto {

PhaseTrajectory dense_samples(const PhaseTrajectory& p, int per_segment) {
  PhaseTrajectory d;
  d.name = p.name;
  d.state_names = p.state_names;
  d.control_names = p.control_names;
  if (p.segments.empty() || per_segment < 1) {
    d.time = p.time;
    d.states = p.states;
    d.controls = p.controls;
    return d;
  }
  const auto add = [&d](double t, std::vector<double> x, std::vector<double> u) {
    d.time.push_back(t);
    d.states.push_back(std::move(x));
    d.controls.push_back(std::move(u));
  };
  for (const auto& seg : p.segments) {
    const double ta = p.time[seg.first], tb = p.time[seg.last];
    int k = seg.first;  // the next point of the segment not yet passed
    if (!d.time.empty() && d.time.back() == ta) ++k;
    // A step this close to a point is the point (their times differ by rounding only).
    const double near = 1e-9 * (tb - ta);
    for (int i = d.time.empty() || d.time.back() != ta ? 0 : 1; i <= per_segment; ++i) {
      const double t = i == per_segment ? tb : ta + (tb - ta) * i / per_segment;
      for (; k <= seg.last && p.time[k] <= t + near; ++k)
        if (d.time.empty() || p.time[k] > d.time.back()) add(p.time[k], p.states[k], p.controls[k]);
      if (d.time.empty() || t > d.time.back() + near) add(t, p.state_at(t), p.control_at(t, seg));
    }
  }
  return d;
}

}  // namespace lobatto
