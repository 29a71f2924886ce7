#include "framework/phase.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "framework/errors.h"

namespace lobatto {

Phase& Phase::states(std::vector<VariableSpec> s) {
  for (const auto& v : s)
    if (!(v.lower <= v.upper))
      throw InputError("phase '" + name_ + "': state '" + v.name + "' has lower bound above upper");
  states_ = std::move(s);
  resize_bounds();
  for (const EndBound& b : end_bounds_) apply(b);
  return *this;
}

Phase& Phase::controls(std::vector<VariableSpec> c) {
  for (const auto& v : c)
    if (!(v.lower <= v.upper))
      throw InputError("phase '" + name_ + "': control '" + v.name + "' has lower bound above upper");
  controls_ = std::move(c);
  return *this;
}

void Phase::resize_bounds() {
  const size_t n = states_.size();
  x0_lower_.assign(n, -kInf);
  x0_upper_.assign(n, kInf);
  xf_lower_.assign(n, -kInf);
  xf_upper_.assign(n, kInf);
  for (size_t i = 0; i < n; ++i) {
    x0_lower_[i] = xf_lower_[i] = states_[i].lower;
    x0_upper_[i] = xf_upper_[i] = states_[i].upper;
  }
}

Phase& Phase::time(double t0, double tf) {
  initial_time(t0, t0);
  return final_time(tf, tf);
}

Phase& Phase::initial_time(double lower, double upper, double guess) {
  if (!(lower <= upper)) throw InputError("phase '" + name_ + "': initial time bounds are crossed");
  t0_ = {"t0", lower, upper};
  t0_guess_ = guess;
  return *this;
}

Phase& Phase::final_time(double lower, double upper, double guess) {
  if (!(lower <= upper)) throw InputError("phase '" + name_ + "': final time bounds are crossed");
  tf_ = {"tf", lower, upper};
  tf_guess_ = guess;
  final_time_given_ = true;
  return *this;
}

Phase& Phase::time_period(double period) {
  if (!(period > 0) || !std::isfinite(period))
    throw InputError("phase '" + name_ + "': a time period must be positive and finite");
  time_period_ = period;
  return *this;
}

namespace {
double pick_guess(double g, const VariableSpec& v) {
  if (std::isfinite(g)) return g;
  if (std::isfinite(v.lower) && std::isfinite(v.upper)) return 0.5 * (v.lower + v.upper);
  if (std::isfinite(v.lower)) return v.lower;
  if (std::isfinite(v.upper)) return v.upper;
  return 0.0;
}
}  // namespace

double Phase::t0_guess() const {
  if (guess_ && !std::isfinite(t0_guess_)) return guess_->initial_time();
  return pick_guess(t0_guess_, t0_);
}

double Phase::tf_guess() const {
  if (guess_ && !std::isfinite(tf_guess_)) return guess_->final_time();
  if (!std::isfinite(tf_guess_) && !std::isfinite(tf_.upper)) return t0_guess() + 1.0;
  return pick_guess(tf_guess_, tf_);
}

// The end bounds are applied to the declared states; before states() they wait for it (the
// builder's calls may come in any order).
void Phase::apply(const EndBound& b) {
  const char* call = b.final ? "final" : "initial";
  std::vector<double>& lower = b.final ? xf_lower_ : x0_lower_;
  std::vector<double>& upper = b.final ? xf_upper_ : x0_upper_;
  if (b.state.empty()) {
    if (b.values.size() != states_.size())
      throw InputError("phase '" + name_ + "': " + call + "() takes " + std::to_string(states_.size()) +
                       " values (one per state), got " + std::to_string(b.values.size()));
    for (size_t i = 0; i < b.values.size(); ++i)
      if (!std::isnan(b.values[i])) lower[i] = upper[i] = b.values[i];
    return;
  }
  const int i = state_index(b.state);
  lower[i] = b.lower;
  upper[i] = b.upper;
}

Phase& Phase::initial(const std::vector<double>& x0) {
  EndBound b{false, x0, "", 0, 0};
  if (!states_.empty()) apply(b);
  end_bounds_.push_back(std::move(b));
  return *this;
}

Phase& Phase::final(const std::vector<double>& xf) {
  EndBound b{true, xf, "", 0, 0};
  if (!states_.empty()) apply(b);
  end_bounds_.push_back(std::move(b));
  return *this;
}

Phase& Phase::initial_state(const std::string& state, double lower, double upper) {
  EndBound b{false, {}, state, lower, upper};
  if (!states_.empty()) apply(b);
  end_bounds_.push_back(std::move(b));
  return *this;
}

Phase& Phase::final_state(const std::string& state, double lower, double upper) {
  EndBound b{true, {}, state, lower, upper};
  if (!states_.empty()) apply(b);
  end_bounds_.push_back(std::move(b));
  return *this;
}

Phase& Phase::initial_control(const std::string& control, double lower, double upper) {
  control_end_bounds_.push_back({false, control, lower, upper});
  return *this;
}

Phase& Phase::final_control(const std::string& control, double lower, double upper) {
  control_end_bounds_.push_back({true, control, lower, upper});
  return *this;
}

Phase& Phase::default_mesh_scale(double k) {
  if (!(k > 0) || !std::isfinite(k))
    throw InputError("phase '" + name_ + "': the default mesh scale must be a positive number, got " +
                     std::to_string(k));
  mesh_scale_ = k;
  return *this;
}

Phase& Phase::segments(int n) {
  if (n < 1) throw InputError("phase '" + name_ + "': segments must be at least 1, got " + std::to_string(n));
  // Far above any NLP this machine could hold (validate() estimates the NLP's memory); the cap only
  // keeps the mesh's own vector from being what runs out of memory first.
  constexpr int kMostSegments = 10'000'000;
  if (n > kMostSegments)
    throw InputError("phase '" + name_ + "': at most " + std::to_string(kMostSegments) + " segments, got " +
                     std::to_string(n));
  mesh_.assign(n, 1.0 / n);
  if (grading_) {
    for (int k = 0; k < n; ++k) mesh_[k] = grading_((k + 1.0) / n) - grading_(static_cast<double>(k) / n);
    for (double f : mesh_)
      if (!(f > 0)) throw InputError("phase '" + name_ + "': the mesh grading is not increasing");
  }
  if (degrees_.size() > 1 && static_cast<int>(degrees_.size()) != n) degrees_.clear();
  return *this;
}

Phase& Phase::mesh_grading(std::function<double(double)> g) {
  grading_ = std::move(g);
  return segments(num_segments());
}

Phase& Phase::mesh(std::vector<double> fractions) {
  if (fractions.empty()) throw InputError("phase '" + name_ + "': a mesh needs at least one segment");
  double sum = 0;
  for (double f : fractions) {
    if (!(f > 0) || !std::isfinite(f))
      throw InputError("phase '" + name_ + "': mesh fractions must be positive finite numbers, got " +
                       std::to_string(f));
    sum += f;
  }
  // A floor on the normalised lengths: a segment of 1e-300 of the phase is a zero-length segment
  // to the transcription (its defects and its re-integration divide by its length).
  constexpr double kSmallest = 1e-9;
  for (double& f : fractions) {
    f /= sum;
    if (!(f >= kSmallest))
      throw InputError("phase '" + name_ + "': a mesh fraction is " + std::to_string(f) +
                       " of the phase after normalisation; each must be at least 1e-9");
  }
  mesh_ = std::move(fractions);
  if (degrees_.size() > 1 && degrees_.size() != mesh_.size()) degrees_.clear();
  return *this;
}

Phase& Phase::time_unit(std::string unit) {
  time_unit_ = std::move(unit);
  return *this;
}

Phase& Phase::common_time(double scale, double offset) {
  if (!(scale > 0) || !std::isfinite(scale) || !std::isfinite(offset))
    throw InputError("phase '" + name_ + "': common_time takes a positive, finite scale and a finite offset");
  common_scale_ = scale;
  common_offset_ = offset;
  return *this;
}

Phase& Phase::outputs(std::vector<std::string> names, std::vector<std::string> units, OutputFunction f) {
  if (units.size() != names.size())
    throw InputError("phase '" + name_ + "': outputs take one unit per name (\"\" for none), got " +
                     std::to_string(names.size()) + " names and " + std::to_string(units.size()) + " units");
  if (!f) throw InputError("phase '" + name_ + "': outputs need a function");
  outputs_.push_back({std::move(names), std::move(units), std::move(f)});
  return *this;
}

Phase& Phase::dense_output(int samples_per_segment) {
  if (samples_per_segment < 1)
    throw InputError("phase '" + name_ + "': dense output takes at least 1 sample per segment, got " +
                     std::to_string(samples_per_segment));
  dense_ = samples_per_segment;
  return *this;
}

Phase& Phase::segment_degrees(std::vector<int> degrees) {
  for (const int d : degrees)
    if (d < 1)
      throw InputError("phase '" + name_ + "': a segment's degree must be at least 1, got " +
                       std::to_string(d));
  degrees_ = std::move(degrees);
  return *this;
}

Phase& Phase::guess(PhaseTrajectory g) {
  if (g.time.empty()) throw InputError("phase '" + name_ + "': the guess has no points");
  if (g.states.size() != g.time.size() || g.controls.size() != g.time.size())
    throw InputError("phase '" + name_ + "': the guess has time, states and controls of unequal length");
  guess_ = std::move(g);
  // Checked against the states and controls now if they are declared, in any case when the phase
  // is added to a problem (check_complete).
  if (!states_.empty()) check_guess();
  return *this;
}

void Phase::check_guess() const {
  if (!guess_) return;
  for (size_t k = 0; k < guess_->time.size(); ++k)
    if (guess_->states[k].size() != states_.size() || guess_->controls[k].size() != controls_.size())
      throw InputError("phase '" + name_ + "': guess point " + std::to_string(k) + " has " +
                       std::to_string(guess_->states[k].size()) + " states and " +
                       std::to_string(guess_->controls[k].size()) + " controls, the phase " +
                       std::to_string(states_.size()) + " and " + std::to_string(controls_.size()));
}

namespace {
std::string interval_text(double lower, double upper) {
  auto num = [](double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  };
  if (lower == upper) return num(lower);
  std::string r = "[";
  r.append(num(lower)).append(", ").append(num(upper)).append("]");
  return r;
}
}  // namespace

// An end value a solver could never reach is the user's mistake: say which before any work.
void Phase::check_end_bounds() const {
  for (size_t i = 0; i < states_.size(); ++i) {
    const VariableSpec& s = states_[i];
    for (const bool final_end : {false, true}) {
      const double lower = final_end ? xf_lower_[i] : x0_lower_[i];
      const double upper = final_end ? xf_upper_[i] : x0_upper_[i];
      // (appended piece by piece: GCC 12's -Wrestrict misfires on a chain of + from a literal)
      std::string what = "phase '";
      what.append(name_).append("': the ").append(final_end ? "final" : "initial");
      what.append(" value of state '").append(s.name).append("' ");
      if (lower > upper)
        throw InputError(what + "has a lower bound above its upper bound (" + interval_text(lower, upper) +
                         ")");
      if (lower > s.upper || upper < s.lower)
        throw InputError(what + "(" + interval_text(lower, upper) + ") is outside the state's bounds " +
                         interval_text(s.lower, s.upper) +
                         "; widen the state's bounds or change the end value");
    }
  }
  for (const ControlEndBound& b : control_end_bounds_) {
    std::string what = "phase '";
    what.append(name_).append("': ").append(b.final ? "final_control" : "initial_control").append("('");
    what.append(b.control).append("') ");
    const auto it = std::find_if(controls_.begin(), controls_.end(),
                                 [&](const VariableSpec& c) { return c.name == b.control; });
    if (it == controls_.end()) {
      std::string valid;
      for (const auto& c : controls_) valid.append(valid.empty() ? "" : ", ").append(c.name);
      throw InputError(what +
                       "names no control of the phase; controls are: " + (valid.empty() ? "none" : valid));
    }
    if (b.lower > b.upper) throw InputError(what + "has a lower bound above its upper bound");
    if (b.lower > it->upper || b.upper < it->lower)
      throw InputError(what + "(" + interval_text(b.lower, b.upper) + ") is outside the control's bounds " +
                       interval_text(it->lower, it->upper));
  }
  for (const auto* list : {&integrals_, &end_points_})
    for (const Deferred& d : *list)
      if (!(d.lower <= d.upper))
        throw InputError("phase '" + name_ + "': constraint '" + d.name + "' has bounds " +
                         interval_text(d.lower, d.upper) + ": the lower bound must not be above the upper");
  for (const ControlSmoothness& c : control_smoothness_) {
    std::string what = "phase '";
    what.append(name_).append("': control_rate/control_continuity('").append(c.control).append("') ");
    if (std::none_of(controls_.begin(), controls_.end(),
                     [&](const VariableSpec& v) { return v.name == c.control; })) {
      std::string valid;
      for (const auto& v : controls_) valid.append(valid.empty() ? "" : ", ").append(v.name);
      throw InputError(what +
                       "names no control of the phase; controls are: " + (valid.empty() ? "none" : valid));
    }
  }
  if (t0_.lower > tf_.upper)
    throw InputError("phase '" + name_ + "': the initial time's lower bound (" +
                     interval_text(t0_.lower, t0_.lower) + ") is above the final time's upper bound (" +
                     interval_text(tf_.upper, tf_.upper) + ")");
}

void Phase::check_complete() const {
  check_end_bounds();
  check_guess();
}

std::vector<std::string> Phase::state_names() const {
  std::vector<std::string> r;
  for (const auto& s : states_) r.push_back(s.name);
  return r;
}

std::vector<std::string> Phase::control_names() const {
  std::vector<std::string> r;
  for (const auto& s : controls_) r.push_back(s.name);
  return r;
}

int Phase::state_index(const std::string& n) const {
  std::string valid;
  for (size_t i = 0; i < states_.size(); ++i) {
    if (states_[i].name == n) return static_cast<int>(i);
    valid += (i ? ", " : "") + states_[i].name;
  }
  throw InputError("phase '" + name_ + "' has no state '" + n + "'; states are: " + valid);
}

std::vector<Phase::PointPiece> Phase::path_constraints(int np) const {
  std::vector<PointPiece> r;
  for (const auto& d : path_)
    r.push_back({d.name, d.make(num_states(), num_controls(), np), {d.lower}, {d.upper}});
  return r;
}

SmoothFunctionPtr Phase::integrand(int np) const {
  return integrand_ ? integrand_(num_states(), num_controls(), np) : nullptr;
}

std::vector<Phase::BoundaryPiece> Phase::boundary_constraints(int np) const {
  std::vector<BoundaryPiece> r;
  for (const auto& d : boundary_)
    r.push_back({d.name, d.make(num_states(), num_controls(), np), d.lower, d.upper, d.ends});
  return r;
}

std::vector<Phase::BoundaryPiece> Phase::end_point_constraints(int np) const {
  std::vector<BoundaryPiece> r;
  for (const auto& d : end_points_)
    r.push_back({d.name, d.make(num_states(), num_controls(), np), d.lower, d.upper, d.ends});
  return r;
}

std::vector<Phase::PointPiece> Phase::integral_constraints(int np) const {
  std::vector<PointPiece> r;
  for (const auto& d : integrals_)
    r.push_back({d.name, d.make(num_states(), num_controls(), np), {d.lower}, {d.upper}});
  return r;
}

Phase& Phase::integral_constraint(const std::string& name, PrebuiltFunction g, double lower, double upper) {
  integrals_.push_back({name, std::move(g.make), lower, upper});
  return *this;
}

Phase& Phase::initial_point(const std::string& name, PrebuiltFunction g, double lower, double upper) {
  end_points_.push_back({name, std::move(g.make), lower, upper, Ends::initial});
  return *this;
}

Phase& Phase::final_point(const std::string& name, PrebuiltFunction g, double lower, double upper) {
  end_points_.push_back({name, std::move(g.make), lower, upper, Ends::final});
  return *this;
}

Phase::ControlSmoothness& Phase::smoothness_of(const std::string& control) {
  for (auto& c : control_smoothness_)
    if (c.control == control) return c;
  control_smoothness_.push_back({control});
  return control_smoothness_.back();
}

Phase& Phase::control_rate(const std::string& control, double lower, double upper) {
  if (!(lower <= upper) || lower == kInf || upper == -kInf)
    throw InputError("phase '" + name_ + "': control_rate('" + control + "', " + interval_text(lower, upper) +
                     "): the bounds must satisfy lower <= upper, with room between them");
  ControlSmoothness& c = smoothness_of(control);
  c.rate_lower = lower;
  c.rate_upper = upper;
  return *this;
}

Phase& Phase::control_continuity(const std::string& control, bool rate) {
  ControlSmoothness& c = smoothness_of(control);
  c.continuous = true;
  c.rate_continuous = c.rate_continuous || rate;
  return *this;
}

Phase::Phase(std::string name, PrebuiltFunction dynamics)
    : name_(std::move(name)), dynamics_(std::move(dynamics.make)) {}

Phase& Phase::path(const std::string& name, PrebuiltFunction g, double lower, double upper) {
  path_.push_back({name, std::move(g.make), lower, upper});
  return *this;
}

Phase& Phase::integral_cost(PrebuiltFunction l) {
  integrand_ = std::move(l.make);
  return *this;
}

Phase& Phase::initial(const std::string& name, PrebuiltFunction g, double lower, double upper) {
  boundary_.push_back({name, std::move(g.make), lower, upper, Ends::initial});
  return *this;
}

Phase& Phase::final(const std::string& name, PrebuiltFunction g, double lower, double upper) {
  boundary_.push_back({name, std::move(g.make), lower, upper, Ends::final});
  return *this;
}

Phase& Phase::boundary(const std::string& name, PrebuiltFunction g, double lower, double upper) {
  boundary_.push_back({name, std::move(g.make), lower, upper, Ends::both});
  return *this;
}

}  // namespace lobatto
