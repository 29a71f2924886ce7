// A problem: ordered phases, static parameters, linkage constraints between phase endpoints,
// and an objective over the endpoints, parameters and the phases' integral costs.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "framework/phase.h"

namespace lobatto {

class Problem;

// Layout of the objective's input: per phase [x0, t0, xf, tf], then the parameters, then per
// phase [u0, uf] (its controls at its first and last point).
struct EndpointLayout {
  std::vector<int> offsets, sizes;
  int parameter_offset = 0, parameters = 0, width = 0;
  std::vector<int> control_offsets, control_sizes;
};

// Where each endpoint block (a phase's initial state, initial time, final state, final time; the
// parameters) starts in an objective's input z, or -1 for a block the objective does not read.
// Reading a block that is not there is a programming error (std::logic_error); `touched`, when
// set, records the blocks read instead.
class EndpointMap {
 public:
  enum Block { initial_state, initial_time, final_state, final_time, initial_control, final_control };
  static EndpointMap all(const EndpointLayout& layout);
  int at(int phase, Block b) const;
  int parameters_at() const;
  int num_blocks() const { return static_cast<int>(start_.size()); }
  std::vector<bool>* touched = nullptr;
  // The map of z restricted to the blocks in `keep` (in this map's order, packed), and the
  // positions in this map's z of the restricted z's entries.
  EndpointMap restricted(const std::vector<bool>& keep, std::vector<int>& positions) const;

 private:
  int block_index(int phase, Block b) const;
  int phases_ = 0;
  std::vector<int> start_, size_;  // per block: 4 per phase, the parameters, then 2 per phase
};

// The endpoint variables of every phase, as the objective sees them.
template <class T>
struct Endpoints {
  const T* z;
  const EndpointMap* map;
  const T* initial_state(int i) const { return z + map->at(i, EndpointMap::initial_state); }
  const T& initial_time(int i) const { return z[map->at(i, EndpointMap::initial_time)]; }
  const T* final_state(int i) const { return z + map->at(i, EndpointMap::final_state); }
  const T& final_time(int i) const { return z[map->at(i, EndpointMap::final_time)]; }
  const T* parameters() const { return z + map->parameters_at(); }
  // The controls at phase i's first and last point.
  const T* initial_control(int i) const { return z + map->at(i, EndpointMap::initial_control); }
  const T* final_control(int i) const { return z + map->at(i, EndpointMap::final_control); }
};

// The Mayer part of an objective as transcriptions use it: a function of the layout's entries
// `inputs` (positions in the full endpoint vector), in that order.
struct EndpointFunction {
  SmoothFunctionPtr fn;  // null: no Mayer term
  std::vector<int> inputs;
};

// The Mayer part of an objective, resolved against the problem when it is transcribed.
struct Objective {
  std::function<EndpointFunction(const Problem&, const EndpointLayout&)> make;
  std::string description;
};

// f(const Endpoints<T>&) -> T. f is differentiated on the endpoint blocks it reads, found by
// evaluating it once in double when the problem is transcribed (a minimum-time objective of a
// two-phase, seven-state problem reads 2 of its 32 endpoint values); so f must read the same
// blocks wherever it is evaluated, and reading another one later is refused (std::logic_error).
template <class F>
Objective endpoint_objective(std::string description, F f) {
  static_assert(
      std::is_invocable_v<const F&, const Endpoints<double>&>,
      "endpoint_objective(description, f): f takes (const auto& e), e the phases' ends (Endpoints), and "
      "returns the value");
  static_assert(detail::returns_scalar<F, const Endpoints<double>&>(),
                "endpoint_objective(description, f): f must return its value, one scalar");
  return {[f](const Problem&, const EndpointLayout& layout) {
            const EndpointMap full = EndpointMap::all(layout);
            std::vector<bool> read(full.num_blocks(), false);
            {
              EndpointMap tracer = full;
              tracer.touched = &read;
              const std::vector<double> z(layout.width, 1.0);
              try {
                (void)f(Endpoints<double>{z.data(), &tracer});
              } catch (...) {
                read.assign(read.size(), true);  // cannot trace: differentiate on everything
              }
            }
            EndpointFunction r;
            const EndpointMap map = full.restricted(read, r.inputs);
            auto g = [f, map](const auto* z, auto* out) {
              using T = std::remove_cv_t<std::remove_pointer_t<decltype(z)>>;
              out[0] = f(Endpoints<T>{z, &map});
            };
            r.fn = make_autodiff(g, static_cast<int>(r.inputs.size()), 1);
            return r;
          },
          std::move(description)};
}
Objective final_value(const std::string& phase, const std::string& state);
Objective final_time(const std::string& phase);
Objective total_time();           // final time of the last phase minus initial time of the first
Objective integral_costs_only();  // no Mayer term: the objective is the integral costs

struct Linkage {
  std::string name, from, to;  // from's final point, to's initial point
  int outputs = 0;
  std::vector<double> lower, upper;
  // f(xa, ta, xb, tb, p, out) over z = [xa, ta, xb, tb, p]
  std::function<SmoothFunctionPtr(int nxa, int nxb, int np)> make;
};

struct Parameter {
  std::string name;
  double lower, upper, guess, scale = 0.0;
};

class Problem {
 public:
  Problem& add(Phase phase);
  Problem& parameter(const std::string& name, double lower, double upper, double guess);
  // scale: the parameter's scale factor (0: chosen automatically, as for a VariableSpec).
  Problem& parameter(const std::string& name, double lower, double upper, double guess, double scale);

  // lower <= f(x_from(tf), tf, x_to(t0), t0, p) <= upper: f(xa, ta, xb, tb, p, out), or without
  // p, writing `outputs` values to out.
  template <class F>
  Problem& link(const std::string& from, const std::string& to, const std::string& name, int outputs, F f,
                std::vector<double> lower, std::vector<double> upper);
  // The same with f prebuilt: a function of z = [xa, ta, xb, tb, p] for the sizes (nxa, nxb, np).
  Problem& link(const std::string& from, const std::string& to, const std::string& name, int outputs,
                PrebuiltFunction f, std::vector<double> lower, std::vector<double> upper);
  // Equal states and times across the junction: the states both phases have by name, each state
  // of either phase without a namesake in the other left unlinked with a warning (warnings());
  // or the named states alone, each of which both phases must have.
  Problem& link_continuity(const std::string& from, const std::string& to);
  Problem& link_continuity(const std::string& from, const std::string& to,
                           const std::vector<std::string>& states);
  // Equal controls across the junction (from's last point, to's first): the controls both phases
  // have by name, or the named ones, each of which both phases must have.
  Problem& link_controls(const std::string& from, const std::string& to,
                         const std::vector<std::string>& controls = {});
  struct ControlLink {
    std::string from, to;
    std::vector<std::pair<int, int>> controls;  // (from's, to's)
  };
  const std::vector<ControlLink>& control_links() const { return control_links_; }
  // What the problem's builder noticed that may be a mistake (printed before a solve).
  const std::vector<std::string>& warnings() const { return warnings_; }

  Problem& minimize(Objective o);
  Problem& maximize(Objective o);

  // A problem-specific summary written into solution.json.
  using Summary = std::function<nlohmann::json(const Trajectory&)>;
  Problem& summary(Summary s);
  // One time axis for every phase, in physical units (e.g. "days since lunar perigee", "day"):
  // each phase's time on it is Phase::common_time's offset + scale t. Plots and trajectory.csv
  // use it; without it, each phase keeps its own time.
  Problem& time_axis(std::string name, std::string unit);
  const std::string& time_axis_name() const { return time_axis_name_; }
  const std::string& time_axis_unit() const { return time_axis_unit_; }
  // Quantities derived from a solution for plots (e.g. Cartesian positions, eccentricity).
  struct Series {
    std::string phase, name, label;  // label: axis text with units
    std::vector<double> time, values;
    std::string time_label = "time";  // the time axis's text, with units
  };
  using SeriesFn = std::function<std::vector<Series>(const Trajectory&)>;
  Problem& series(SeriesFn f);
  const SeriesFn& series() const { return series_; }
  // Published optimum (for relative errors in benchmarks and tests).
  Problem& published_optimum(double value, std::string source);

  int num_phases() const { return static_cast<int>(phases_.size()); }
  const Phase& phase(int i) const { return phases_.at(i); }
  Phase& phase(int i) { return phases_.at(i); }
  int phase_index(const std::string& name) const;  // throws InputError listing the phases
  const std::vector<Parameter>& parameters() const { return parameters_; }
  const std::vector<Linkage>& linkages() const { return linkages_; }
  const Objective& objective() const { return objective_; }
  double objective_sign() const { return sign_; }  // +1 minimise, -1 maximise
  EndpointLayout endpoint_layout() const;
  const Summary& summary() const { return summary_; }
  std::optional<double> published_value() const { return published_; }
  const std::string& published_source() const { return published_source_; }

 private:
  Problem& link_state_pairs(const std::string& from, const std::string& to,
                            std::vector<std::pair<int, int>> pairs);
  std::vector<Phase> phases_;
  std::vector<Parameter> parameters_;
  std::vector<Linkage> linkages_;
  std::vector<ControlLink> control_links_;
  std::vector<std::string> warnings_;
  Objective objective_ = integral_costs_only();
  double sign_ = 1.0;
  Summary summary_;
  std::string time_axis_name_, time_axis_unit_;
  SeriesFn series_;
  std::optional<double> published_;
  std::string published_source_;
};

template <class F>
Problem& Problem::link(const std::string& from, const std::string& to, const std::string& name, int outputs,
                       F f, std::vector<double> lower, std::vector<double> upper) {
  Linkage l;
  l.name = name;
  l.from = from;
  l.to = to;
  l.outputs = outputs;
  l.lower = std::move(lower);
  l.upper = std::move(upper);
  using P = const double*;
  constexpr bool with_p = std::is_invocable_v<const F&, P, const double&, P, const double&, P, double*>;
  constexpr bool without_p = std::is_invocable_v<const F&, P, const double&, P, const double&, double*>;
  static_assert(
      with_p || without_p,
      "link(from, to, name, outputs, f, lower, upper): f takes (xa, ta, xb, tb, out) or (xa, ta, xb, tb, "
      "p, out), writing its outputs to out");
  if constexpr (with_p || without_p)
    l.make = [f, outputs](int nxa, int nxb, int np) {
      auto g = [f, nxa, nxb](const auto* z, auto* out) {
        if constexpr (with_p)
          f(z, z[nxa], z + nxa + 1, z[nxa + nxb + 1], z + nxa + nxb + 2, out);
        else
          f(z, z[nxa], z + nxa + 1, z[nxa + nxb + 1], out);
      };
      return make_autodiff(g, nxa + nxb + 2 + np, outputs);
    };
  phase_index(from);
  phase_index(to);
  linkages_.push_back(std::move(l));
  return *this;
}

}  // namespace lobatto
