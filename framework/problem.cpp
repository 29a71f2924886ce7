#include "framework/problem.h"

#include "framework/errors.h"

namespace lobatto {

Problem& Problem::add(Phase phase) {
  for (const auto& p : phases_)
    if (p.name() == phase.name()) throw InputError("two phases are named '" + phase.name() + "'");
  phases_.push_back(std::move(phase));
  return *this;
}

Problem& Problem::parameter(const std::string& name, double lower, double upper, double guess) {
  parameters_.push_back({name, lower, upper, guess});
  return *this;
}

Problem& Problem::link_continuity(const std::string& from, const std::string& to) {
  const Phase& a = phases_.at(phase_index(from));
  const Phase& b = phases_.at(phase_index(to));
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < a.num_states(); ++i)
    for (int j = 0; j < b.num_states(); ++j)
      if (a.state_specs()[i].name == b.state_specs()[j].name) pairs.push_back({i, j});
  const int n = static_cast<int>(pairs.size()) + 1;
  return link(
      from, to, "continuity", n,
      [pairs](const auto* xa, const auto& ta, const auto* xb, const auto& tb, const auto*,
              auto* out) {
        for (size_t k = 0; k < pairs.size(); ++k) out[k] = xb[pairs[k].second] - xa[pairs[k].first];
        out[pairs.size()] = tb - ta;
      },
      std::vector<double>(n, 0.0), std::vector<double>(n, 0.0));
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
  l.width = off + l.parameters;
  return l;
}

Objective final_value(const std::string& phase, const std::string& state) {
  return {[phase, state](const Problem& pr, const EndpointLayout& layout) {
            const int i = pr.phase_index(phase);
            const int k = pr.phase(i).state_index(state);
            const int at = layout.offsets[i] + layout.sizes[i] + 1 + k;
            auto g = [at](const auto* z, auto* out) { out[0] = z[at]; };
            return make_autodiff(g, layout.width, 1);
          },
          state + "(tf) of " + phase};
}

Objective final_time(const std::string& phase) {
  return {[phase](const Problem& pr, const EndpointLayout& layout) {
            const int i = pr.phase_index(phase);
            const int at = layout.offsets[i] + 2 * layout.sizes[i] + 1;
            auto g = [at](const auto* z, auto* out) { out[0] = z[at]; };
            return make_autodiff(g, layout.width, 1);
          },
          "final time of " + phase};
}

Objective total_time() {
  return {[](const Problem& pr, const EndpointLayout& layout) {
            const int last = pr.num_phases() - 1;
            const int t0 = layout.offsets[0] + layout.sizes[0];
            const int tf = layout.offsets[last] + 2 * layout.sizes[last] + 1;
            auto g = [t0, tf](const auto* z, auto* out) { out[0] = z[tf] - z[t0]; };
            return make_autodiff(g, layout.width, 1);
          },
          "total time"};
}

Objective integral_costs_only() {
  return {[](const Problem&, const EndpointLayout&) { return SmoothFunctionPtr(); },
          "integral cost"};
}

}  // namespace lobatto
