#include "framework/problem.h"

#include <algorithm>
#include <stdexcept>

#include "framework/errors.h"

namespace lobatto {

Problem& Problem::add(Phase phase) {
  for (const auto& p : phases_)
    if (p.name() == phase.name()) throw InputError("two phases are named '" + phase.name() + "'");
  phase.check_complete();
  phases_.push_back(std::move(phase));
  return *this;
}

Problem& Problem::parameter(const std::string& name, double lower, double upper, double guess) {
  return parameter(name, lower, upper, guess, 0.0);
}

Problem& Problem::parameter(const std::string& name, double lower, double upper, double guess, double scale) {
  parameters_.push_back({name, lower, upper, guess, scale});
  return *this;
}

Problem& Problem::link(const std::string& from, const std::string& to, const std::string& name, int outputs,
                       PrebuiltFunction f, std::vector<double> lower, std::vector<double> upper) {
  phase_index(from);
  phase_index(to);
  linkages_.push_back({name, from, to, outputs, std::move(lower), std::move(upper), std::move(f.make)});
  return *this;
}

// Equal states (the pairs of indices) and times across a junction.
Problem& Problem::link_state_pairs(const std::string& from, const std::string& to,
                                   std::vector<std::pair<int, int>> pairs) {
  const int n = static_cast<int>(pairs.size()) + 1;
  return link(
      from, to, "continuity", n,
      [pairs](const auto* xa, const auto& ta, const auto* xb, const auto& tb, const auto*, auto* out) {
        for (size_t k = 0; k < pairs.size(); ++k) out[k] = xb[pairs[k].second] - xa[pairs[k].first];
        out[pairs.size()] = tb - ta;
      },
      std::vector<double>(n, 0.0), std::vector<double>(n, 0.0));
}

Problem& Problem::link_continuity(const std::string& from, const std::string& to) {
  const Phase& a = phases_.at(phase_index(from));
  const Phase& b = phases_.at(phase_index(to));
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < a.num_states(); ++i)
    for (int j = 0; j < b.num_states(); ++j)
      if (a.state_specs()[i].name == b.state_specs()[j].name) pairs.push_back({i, j});
  auto unmatched = [&](const Phase& p, const Phase& other) {
    const auto names = other.state_names();
    for (const auto& s : p.state_specs())
      if (std::find(names.begin(), names.end(), s.name) == names.end())
        warnings_.push_back("link_continuity(" + from + ", " + to + "): state '" + s.name + "' of phase '" +
                            p.name() + "' has no state of that name in phase '" + other.name() +
                            "' and is not linked (name the linked states to silence this)");
  };
  unmatched(a, b);
  unmatched(b, a);
  return link_state_pairs(from, to, std::move(pairs));
}

Problem& Problem::link_continuity(const std::string& from, const std::string& to,
                                  const std::vector<std::string>& states) {
  const Phase& a = phases_.at(phase_index(from));
  const Phase& b = phases_.at(phase_index(to));
  std::vector<std::pair<int, int>> pairs;
  for (const auto& s : states) pairs.push_back({a.state_index(s), b.state_index(s)});
  return link_state_pairs(from, to, std::move(pairs));
}

Problem& Problem::link_controls(const std::string& from, const std::string& to,
                                const std::vector<std::string>& controls) {
  const Phase& a = phases_.at(phase_index(from));
  const Phase& b = phases_.at(phase_index(to));
  auto index = [&](const Phase& p, const std::string& name) {
    const auto names = p.control_names();
    const auto it = std::find(names.begin(), names.end(), name);
    if (it != names.end()) return static_cast<int>(it - names.begin());
    std::string valid;
    for (const auto& n : names) valid.append(valid.empty() ? "" : ", ").append(n);
    throw InputError("link_controls(" + from + ", " + to + "): phase '" + p.name() + "' has no control '" +
                     name + "'; its controls are: " + (valid.empty() ? "none" : valid));
  };
  ControlLink link{from, to, {}};
  if (controls.empty()) {
    for (const auto& name : a.control_names())
      for (const auto& other : b.control_names())
        if (name == other) link.controls.push_back({index(a, name), index(b, name)});
    if (link.controls.empty())
      throw InputError("link_controls(" + from + ", " + to +
                       "): the phases have no control of the same name");
  }
  for (const auto& name : controls) link.controls.push_back({index(a, name), index(b, name)});
  control_links_.push_back(std::move(link));
  return *this;
}

Problem& Problem::minimize(Objective o) {
  objective_ = std::move(o);
  sign_ = 1.0;
  return *this;
}

Problem& Problem::maximize(Objective o) {
  objective_ = std::move(o);
  sign_ = -1.0;
  return *this;
}

Problem& Problem::time_axis(std::string name, std::string unit) {
  if (name.empty()) throw InputError("time_axis needs a name, e.g. \"days since launch\"");
  time_axis_name_ = std::move(name);
  time_axis_unit_ = std::move(unit);
  return *this;
}

Problem& Problem::summary(Summary s) {
  summary_ = std::move(s);
  return *this;
}

Problem& Problem::series(SeriesFn f) {
  series_ = std::move(f);
  return *this;
}

Problem& Problem::published_optimum(double value, std::string source) {
  published_ = value;
  published_source_ = std::move(source);
  return *this;
}

int Problem::phase_index(const std::string& name) const {
  std::string valid;
  for (int i = 0; i < num_phases(); ++i) {
    if (phases_[i].name() == name) return i;
    valid += (i ? ", " : "") + phases_[i].name();
  }
  throw InputError("no phase named '" + name + "'; phases are: " + valid);
}

EndpointLayout Problem::endpoint_layout() const {
  EndpointLayout l;
  int off = 0;
  for (const auto& p : phases_) {
    l.offsets.push_back(off);
    l.sizes.push_back(p.num_states());
    off += 2 * p.num_states() + 2;
  }
  l.parameter_offset = off;
  l.parameters = static_cast<int>(parameters_.size());
  off += l.parameters;
  for (const auto& p : phases_) {
    l.control_offsets.push_back(off);
    l.control_sizes.push_back(p.num_controls());
    off += 2 * p.num_controls();
  }
  l.width = off;
  return l;
}

EndpointMap EndpointMap::all(const EndpointLayout& layout) {
  EndpointMap m;
  m.phases_ = static_cast<int>(layout.offsets.size());
  for (size_t i = 0; i < layout.offsets.size(); ++i) {
    const int o = layout.offsets[i], n = layout.sizes[i];
    m.start_.insert(m.start_.end(), {o, o + n, o + n + 1, o + 2 * n + 1});
    m.size_.insert(m.size_.end(), {n, 1, n, 1});
  }
  m.start_.push_back(layout.parameter_offset);
  m.size_.push_back(layout.parameters);
  for (size_t i = 0; i < layout.control_offsets.size(); ++i) {
    const int o = layout.control_offsets[i], n = layout.control_sizes[i];
    m.start_.insert(m.start_.end(), {o, o + n});
    m.size_.insert(m.size_.end(), {n, n});
  }
  return m;
}

int EndpointMap::block_index(int phase, Block b) const {
  if (phase < 0 || phase >= phases_)
    throw std::logic_error("an objective asked for the endpoints of phase " + std::to_string(phase) + " of " +
                           std::to_string(phases_));
  if (b == initial_control || b == final_control) {
    const int k = 4 * phases_ + 1 + 2 * phase + (b == final_control ? 1 : 0);
    if (k >= num_blocks())
      throw std::logic_error("an objective asked for the controls of phase " + std::to_string(phase) +
                             ", which its endpoint layout does not have");
    return k;
  }
  return 4 * phase + static_cast<int>(b);
}

int EndpointMap::at(int phase, Block b) const {
  const int k = block_index(phase, b);
  if (touched) (*touched)[k] = true;
  if (start_[k] < 0) {
    static const char* names[] = {"initial state", "initial time",    "final state",
                                  "final time",    "initial control", "final control"};
    throw std::logic_error(std::string("the objective read the ") + names[b] + " of phase " +
                           std::to_string(phase) +
                           ", which it did not read when the problem was transcribed: an endpoint objective "
                           "must read the same endpoint values wherever it is evaluated");
  }
  return start_[k];
}

int EndpointMap::parameters_at() const {
  const int k = 4 * phases_;
  if (touched) (*touched)[k] = true;
  if (start_[k] < 0)
    throw std::logic_error(
        "the objective read the parameters, which it did not read when the problem was transcribed: an "
        "endpoint objective must read the same endpoint values wherever it is evaluated");
  return start_[k];
}

EndpointMap EndpointMap::restricted(const std::vector<bool>& keep, std::vector<int>& positions) const {
  EndpointMap m;
  m.phases_ = phases_;
  positions.clear();
  for (int k = 0; k < num_blocks(); ++k) {
    m.size_.push_back(size_[k]);
    m.start_.push_back(keep[k] ? static_cast<int>(positions.size()) : -1);
    if (keep[k])
      for (int j = 0; j < size_[k]; ++j) positions.push_back(start_[k] + j);
  }
  return m;
}

namespace {
// The objective z[0] - z[1] (or z[0] alone) of endpoint entries `inputs`.
EndpointFunction entries(std::vector<int> inputs, bool difference) {
  EndpointFunction r;
  r.inputs = std::move(inputs);
  auto g = [difference](const auto* z, auto* out) { out[0] = difference ? z[0] - z[1] : z[0]; };
  r.fn = make_autodiff(g, static_cast<int>(r.inputs.size()), 1);
  return r;
}
}  // namespace

Objective final_value(const std::string& phase, const std::string& state) {
  return {[phase, state](const Problem& pr, const EndpointLayout& layout) {
            const int i = pr.phase_index(phase);
            const int k = pr.phase(i).state_index(state);
            return entries({EndpointMap::all(layout).at(i, EndpointMap::final_state) + k}, false);
          },
          state + "(tf) of " + phase};
}

Objective final_time(const std::string& phase) {
  return {[phase](const Problem& pr, const EndpointLayout& layout) {
            return entries({EndpointMap::all(layout).at(pr.phase_index(phase), EndpointMap::final_time)},
                           false);
          },
          "final time of " + phase};
}

Objective total_time() {
  return {[](const Problem& pr, const EndpointLayout& layout) {
            const EndpointMap map = EndpointMap::all(layout);
            return entries(
                {map.at(pr.num_phases() - 1, EndpointMap::final_time), map.at(0, EndpointMap::initial_time)},
                true);
          },
          "total time"};
}

Objective integral_costs_only() {
  return {[](const Problem&, const EndpointLayout&) { return EndpointFunction{}; }, "integral cost"};
}

}  // namespace lobatto
