// A phase: named states and controls with bounds, dynamics, time bounds, boundary and path
// constraints, an integral cost, a mesh and an initial guess. Every function is a functor
// templated on the scalar type; derivatives come from automatic differentiation.
#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "framework/smooth_function.h"
#include "framework/trajectory.h"

namespace lobatto {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kFree = std::numeric_limits<double>::quiet_NaN();

struct VariableSpec {
  std::string name;
  double lower = -kInf;
  double upper = kInf;
  double scale = 0.0;  // 0: chosen automatically from the guess and bounds
  // > 0: an angle-like control, the dynamics unchanged by u -> u + period. Its bounds then only
  // choose a window of the circle, and a solution on one of them is an artefact of the window:
  // solve() widens the bounds by a period each side and re-solves (see framework/solve.h).
  double period = 0.0;
  std::string unit = "";  // e.g. "km"; written with the solution (solution.json, CSV headers)
};

// A constraint lower <= g(...) <= upper with a name that appears in diagnostics.
struct ConstraintSpec {
  std::string name;
  std::vector<double> lower, upper;
};

// Builds the differentiable function once the sizes (states, controls, parameters) are known.
using FunctionFactory = std::function<SmoothFunctionPtr(int nx, int nu, int np)>;

// A piece given as a differentiable function already (an expression graph's, see
// framework/expression_tape.h) instead of a templated functor. A distinct type, so that passing a
// lambda never considers it.
struct PrebuiltFunction {
  FunctionFactory make;
};

class Phase {
 public:
  // Dynamics: f(x, u, t, dx) or f(x, u, p, t, dx), x/u/p pointers to T, t a T.
  template <class Dynamics>
  Phase(std::string name, Dynamics dynamics);
  // The prebuilt forms take the same inputs z as the functor forms below, as SmoothFunctions:
  // dynamics and path constraints [x, u, p, t], boundary functions as boundary_constraints() says.
  Phase(std::string name, PrebuiltFunction dynamics);

  Phase& states(std::vector<VariableSpec> s);
  Phase& controls(std::vector<VariableSpec> c);

  Phase& time(double t0, double tf);  // both fixed
  Phase& initial_time(double lower, double upper, double guess = kFree);
  Phase& final_time(double lower, double upper, double guess = kFree);
  // The phase is unchanged when all its times shift by `period` (its dynamics and constraints
  // are periodic in absolute time, e.g. a moon on a closed orbit). When every phase declares
  // one, a solution with a time on a bound is an artefact of the time window: solve() shifts
  // it by a period into the window and re-solves (see framework/solve.h).
  Phase& time_period(double period);
  double time_period() const { return time_period_; }

  // Bounds on the endpoint states themselves (kFree leaves a state free).
  Phase& initial(const std::vector<double>& x0);
  Phase& final(const std::vector<double>& xf);
  Phase& initial_state(const std::string& state, double value) { return initial_state(state, value, value); }
  Phase& initial_state(const std::string& state, double lower, double upper);
  Phase& final_state(const std::string& state, double value) { return final_state(state, value, value); }
  Phase& final_state(const std::string& state, double lower, double upper);
  // Bounds on a control at the phase's first or last point (within its own bounds): a force
  // that must end at zero, a throttle that starts full. With Radau the first point's control is
  // the first segment's polynomial there.
  Phase& initial_control(const std::string& control, double value) {
    return initial_control(control, value, value);
  }
  Phase& initial_control(const std::string& control, double lower, double upper);
  Phase& final_control(const std::string& control, double value) {
    return final_control(control, value, value);
  }
  Phase& final_control(const std::string& control, double lower, double upper);
  struct ControlEndBound {
    bool final;
    std::string control;
    double lower, upper;
  };
  const std::vector<ControlEndBound>& control_end_bounds() const { return control_end_bounds_; }

  // lower <= g(x, t) <= upper at the initial / final point; g may also take (x, t, p).
  template <class G>
  Phase& initial(const std::string& name, G g, double lower, double upper);
  template <class G>
  Phase& final(const std::string& name, G g, double lower, double upper);
  // lower <= g(x0, t0, xf, tf) <= upper (or g(x0, t0, xf, tf, p)), a scalar function of both ends.
  template <class G>
  Phase& boundary(const std::string& name, G g, double lower, double upper);
  Phase& initial(const std::string& name, PrebuiltFunction g, double lower, double upper);
  Phase& final(const std::string& name, PrebuiltFunction g, double lower, double upper);
  Phase& boundary(const std::string& name, PrebuiltFunction g, double lower, double upper);

  // lower <= g(x, u, t) <= upper (or g(x, u, p, t)) at every point where a control is a variable.
  template <class G>
  Phase& path(const std::string& name, G g, double lower, double upper);
  // Adds the integral of L(x, u, t) (or L(x, u, p, t)) over the phase to the objective.
  template <class L>
  Phase& integral_cost(L l);
  Phase& path(const std::string& name, PrebuiltFunction g, double lower, double upper);
  Phase& integral_cost(PrebuiltFunction l);
  // lower <= the integral of g(x, u, t) (or g(x, u, p, t)) over the phase <= upper: an
  // isoperimetric constraint, taken with the transcription's quadrature (the integral cost's).
  template <class G>
  Phase& integral_constraint(const std::string& name, G g, double lower, double upper);
  Phase& integral_constraint(const std::string& name, PrebuiltFunction g, double lower, double upper);
  // lower <= g(x, u, t) <= upper (or g(x, u, p, t)), g as a path constraint's, at the phase's
  // first or last point only: an end condition or an end value that reads the controls.
  template <class G>
  Phase& initial_point(const std::string& name, G g, double lower, double upper);
  template <class G>
  Phase& final_point(const std::string& name, G g, double lower, double upper);
  Phase& initial_point(const std::string& name, PrebuiltFunction g, double lower, double upper);
  Phase& final_point(const std::string& name, PrebuiltFunction g, double lower, double upper);

  // lower <= du/dt <= upper for a control, at every point of every segment: the rate of the
  // segment's control interpolant (the one dense output samples).
  Phase& control_rate(const std::string& control, double lower, double upper);
  // The control's interpolants meet where segments meet, and with `rate` their rates too. The
  // fixed schemes' interpolants share the point between segments, so they always meet; Radau's
  // are separate polynomials through each segment's Radau points unless this ties them.
  Phase& control_continuity(const std::string& control, bool rate = false);
  struct ControlSmoothness {
    std::string control;
    double rate_lower = -kInf, rate_upper = kInf;
    bool continuous = false, rate_continuous = false;
  };
  const std::vector<ControlSmoothness>& control_smoothness() const { return control_smoothness_; }

  // n segments: uniform, or distributed by the grading when one is set.
  Phase& segments(int n);
  Phase& mesh(std::vector<double> fractions);  // segment lengths, normalised to sum 1
  // A monotone map g of [0, 1] onto [0, 1]: segment k of n spans [g(k/n), g((k+1)/n)] of the
  // phase. It stays in force when the number of segments changes (e.g. by --segments).
  Phase& mesh_grading(std::function<double(double)> g);
  // Multiplies the default segment count of the problem's registration (ProblemInfo::
  // default_segments, tuned for its reference settings) when no --segments is given: a problem
  // whose settings lengthen a phase (e.g. more revolutions of a spiral) keeps its resolution per
  // unit of motion. Explicit --segments, --mesh and segments() are used as given.
  Phase& default_mesh_scale(double k);
  double default_mesh_scale() const { return mesh_scale_; }
  // The polynomial degree of each segment, for a transcription that takes one per segment
  // (radau; the others have a fixed degree and refuse it): one value for every segment, or one
  // per segment; none: the transcription's default. Kept when the mesh changes if it still fits.
  Phase& segment_degrees(std::vector<int> degrees);

  // The unit of the phase's time (e.g. "TU_E", "s"), written with the solution.
  Phase& time_unit(std::string unit);
  const std::string& time_unit() const { return time_unit_; }
  // The phase's time on the problem's common time axis (Problem::time_axis): offset + scale t.
  Phase& common_time(double scale, double offset = 0.0);
  double common_time_scale() const { return common_scale_; }
  double common_time_offset() const { return common_offset_; }
  // Quantities derived from the solution, written at the dense output's samples
  // (phases[i].outputs, <phase>-dense.csv; e.g. Cartesian position from orbital elements):
  // f(x, u, p, t, out) writes one value per name. Plain doubles: nothing is differentiated.
  using OutputFunction =
      std::function<void(const double* x, const double* u, const double* p, double t, double* out)>;
  struct Output {
    std::vector<std::string> names, units;
    OutputFunction f;
  };
  Phase& outputs(std::vector<std::string> names, std::vector<std::string> units, OutputFunction f);
  const std::vector<Output>& outputs() const { return outputs_; }

  // Dense output's samples per segment when the solve asks for none (--dense): for a phase whose
  // segments each span much motion (a revolution of a spiral), more than the default 10.
  Phase& dense_output(int samples_per_segment);
  int dense_output() const { return dense_; }

  // Initial guess: sampled states and controls over time (interpolated onto the mesh).
  Phase& guess(PhaseTrajectory g);

  // --- read access for transcriptions ---
  const std::string& name() const { return name_; }
  int num_states() const { return static_cast<int>(states_.size()); }
  int num_controls() const { return static_cast<int>(controls_.size()); }
  const std::vector<VariableSpec>& state_specs() const { return states_; }
  const std::vector<VariableSpec>& control_specs() const { return controls_; }
  std::vector<std::string> state_names() const;
  std::vector<std::string> control_names() const;
  int state_index(const std::string& n) const;  // throws InputError listing valid names
  // Throws InputError if what was given in any order does not fit together (a guess's sizes);
  // Problem::add calls it.
  void check_complete() const;
  const VariableSpec& t0() const { return t0_; }
  const VariableSpec& tf() const { return tf_; }
  bool final_time_given() const { return final_time_given_; }
  double t0_guess() const;
  double tf_guess() const;
  const std::vector<double>& initial_lower() const { return x0_lower_; }
  const std::vector<double>& initial_upper() const { return x0_upper_; }
  const std::vector<double>& final_lower() const { return xf_lower_; }
  const std::vector<double>& final_upper() const { return xf_upper_; }
  const std::vector<double>& mesh_fractions() const { return mesh_; }
  int num_segments() const { return static_cast<int>(mesh_.size()); }
  const std::vector<int>& segment_degrees() const { return degrees_; }
  const std::optional<PhaseTrajectory>& guess() const { return guess_; }

  // The per-point pieces, materialised for np parameters. z = [x, u, p, t].
  struct PointPiece {
    std::string name;
    SmoothFunctionPtr fn;
    std::vector<double> lower, upper;  // empty for dynamics and the integrand
  };
  SmoothFunctionPtr dynamics(int np) const { return dynamics_(num_states(), num_controls(), np); }
  std::vector<PointPiece> path_constraints(int np) const;
  SmoothFunctionPtr integrand(int np) const;  // null when there is no integral cost
  // A boundary function reads the ends it is written for: an initial() one z = [x0, t0, p], a
  // final() one [xf, tf, p], a boundary() one [x0, t0, xf, tf, p]. It is differentiated on those
  // inputs alone (an initial condition of a 7-state phase has 8 inputs, not 16).
  enum class Ends { initial, final, both };
  struct BoundaryPiece {
    std::string name;
    SmoothFunctionPtr fn;
    double lower, upper;
    Ends ends;
  };
  std::vector<BoundaryPiece> boundary_constraints(int np) const;
  // initial_point() and final_point(): functions of a point's z = [x, u, p, t], ends initial or final.
  std::vector<BoundaryPiece> end_point_constraints(int np) const;
  std::vector<PointPiece> integral_constraints(int np) const;

 private:
  void resize_bounds();
  // A bound on the initial or final states, as given: kept, so that it is applied whenever the
  // states are declared (before or after it) and again if they are declared anew.
  struct EndBound {
    bool final = false;
    std::vector<double> values;  // initial(values) / final(values); empty: one named state
    std::string state;
    double lower = 0, upper = 0;
  };
  void apply(const EndBound& b);
  void check_guess() const;
  void check_end_bounds() const;
  std::vector<EndBound> end_bounds_;
  struct Deferred {
    std::string name;
    FunctionFactory make;
    double lower, upper;
    Ends ends = Ends::both;  // boundary functions only
  };

  std::string name_;
  FunctionFactory dynamics_;
  std::vector<VariableSpec> states_, controls_;
  VariableSpec t0_{"t0", 0.0, 0.0}, tf_{"tf", 1.0, 1.0};
  bool final_time_given_ = false;  // the initial time defaults to a fixed 0, the final has none
  double t0_guess_ = kFree, tf_guess_ = kFree;
  double time_period_ = 0.0;
  std::vector<double> x0_lower_, x0_upper_, xf_lower_, xf_upper_;
  ControlSmoothness& smoothness_of(const std::string& control);
  std::vector<Deferred> path_, boundary_, end_points_, integrals_;
  FunctionFactory integrand_;
  std::vector<double> mesh_ = std::vector<double>(10, 0.1);
  std::function<double(double)> grading_;
  double mesh_scale_ = 1.0;
  std::vector<int> degrees_;
  int dense_ = 10;
  std::string time_unit_;
  double common_scale_ = 1.0, common_offset_ = 0.0;
  std::vector<Output> outputs_;
  std::optional<PhaseTrajectory> guess_;
  std::vector<ControlEndBound> control_end_bounds_;
  std::vector<ControlSmoothness> control_smoothness_;
};

// ----- implementation of the templates -----

namespace detail {
template <class T>
using cptr = const T*;

// The callbacks' signatures, checked once with double (the static_asserts at each builder call
// are the first and only error a wrong one gives, worded for the user; nothing is instantiated
// after them, so the error is not repeated for every dual-number width).
template <class G>
inline constexpr bool point_with_p =
    std::is_invocable_v<const G&, cptr<double>, cptr<double>, cptr<double>, const double&>;
template <class G>
inline constexpr bool point_without_p =
    std::is_invocable_v<const G&, cptr<double>, cptr<double>, const double&>;
template <class G>
inline constexpr bool end_with_p = std::is_invocable_v<const G&, cptr<double>, const double&, cptr<double>>;
template <class G>
inline constexpr bool end_without_p = std::is_invocable_v<const G&, cptr<double>, const double&>;
template <class G>
inline constexpr bool both_ends_with_p =
    std::is_invocable_v<const G&, cptr<double>, const double&, cptr<double>, const double&, cptr<double>>;
template <class G>
inline constexpr bool both_ends_without_p =
    std::is_invocable_v<const G&, cptr<double>, const double&, cptr<double>, const double&>;

// One value: not void, not a vector.
template <class R>
inline constexpr bool is_scalar_result = std::is_convertible_v<R, double>;
template <class G, class... Args>
constexpr bool returns_scalar() {
  if constexpr (std::is_invocable_v<const G&, Args...>)
    return is_scalar_result<std::invoke_result_t<const G&, Args...>>;
  else
    return false;
}
template <class G>
constexpr bool point_returns_scalar() {
  if constexpr (point_with_p<G>)
    return returns_scalar<G, cptr<double>, cptr<double>, cptr<double>, const double&>();
  else
    return returns_scalar<G, cptr<double>, cptr<double>, const double&>();
}
template <class G>
constexpr bool end_returns_scalar() {
  if constexpr (end_with_p<G>)
    return returns_scalar<G, cptr<double>, const double&, cptr<double>>();
  else
    return returns_scalar<G, cptr<double>, const double&>();
}
template <class G>
constexpr bool both_ends_return_scalar() {
  if constexpr (both_ends_with_p<G>)
    return returns_scalar<G, cptr<double>, const double&, cptr<double>, const double&, cptr<double>>();
  else
    return returns_scalar<G, cptr<double>, const double&, cptr<double>, const double&>();
}

// Call g with or without the parameter pointer, whichever it accepts.
template <class T, class G>
T call_point(const G& g, const T* x, const T* u, const T* p, const T& t) {
  if constexpr (point_with_p<G>)
    return T(g(x, u, p, t));
  else
    return T(g(x, u, t));
}
template <class T, class G>
T call_end(const G& g, const T* x, const T& t, const T* p) {
  if constexpr (end_with_p<G>)
    return T(g(x, t, p));
  else
    return T(g(x, t));
}
template <class T, class G>
T call_boundary(const G& g, const T* x0, const T& t0, const T* xf, const T& tf, const T* p) {
  if constexpr (both_ends_with_p<G>)
    return T(g(x0, t0, xf, tf, p));
  else
    return T(g(x0, t0, xf, tf));
}
}  // namespace detail

template <class Dynamics>
Phase::Phase(std::string name, Dynamics dynamics) : name_(std::move(name)) {
  constexpr bool with_p = std::is_invocable_v<const Dynamics&, detail::cptr<double>, detail::cptr<double>,
                                              detail::cptr<double>, const double&, double*>;
  constexpr bool without_p = std::is_invocable_v<const Dynamics&, detail::cptr<double>, detail::cptr<double>,
                                                 const double&, double*>;
  static_assert(with_p || without_p, "dynamics take (x, u, t, dx) or (x, u, p, t, dx), writing dx");
  if constexpr (with_p || without_p)
    dynamics_ = [dyn = std::move(dynamics)](int nx, int nu, int np) {
      auto f = [dyn, nx, nu, np](const auto* z, auto* out) {
        using T = std::remove_cv_t<std::remove_pointer_t<decltype(z)>>;
        const T* x = z;
        const T* u = z + nx;
        const T* p = z + nx + nu;
        const T& t = z[nx + nu + np];
        if constexpr (with_p)
          dyn(x, u, p, t, out);
        else
          dyn(x, u, t, out);
      };
      return make_autodiff(f, nx + nu + np + 1, nx);
    };
}

namespace detail {
template <class G>
inline constexpr bool point_callable = point_with_p<G> || point_without_p<G>;
// A scalar function g(x, u, t) or g(x, u, p, t) of a point's z = [x, u, p, t].
template <class G>
FunctionFactory point_function(G g) {
  return [g](int nx, int nu, int np) {
    auto f = [g, nx, nu, np](const auto* z, auto* out) {
      out[0] = call_point(g, z, z + nx, z + nx + nu, z[nx + nu + np]);
    };
    return make_autodiff(f, nx + nu + np + 1, 1);
  };
}
}  // namespace detail

template <class G>
Phase& Phase::path(const std::string& name, G g, double lower, double upper) {
  static_assert(detail::point_callable<G>,
                "a path constraint takes (x, u, t) or (x, u, p, t) and returns its value");
  static_assert(!detail::point_callable<G> || detail::point_returns_scalar<G>(),
                "a path constraint must return its value, one scalar");
  if constexpr (detail::point_callable<G> && detail::point_returns_scalar<G>())
    path_.push_back({name, detail::point_function(g), lower, upper});
  return *this;
}

template <class L>
Phase& Phase::integral_cost(L l) {
  static_assert(detail::point_callable<L>,
                "an integral cost takes (x, u, t) or (x, u, p, t) and returns the integrand");
  static_assert(!detail::point_callable<L> || detail::point_returns_scalar<L>(),
                "an integral cost must return the integrand, one scalar");
  if constexpr (detail::point_callable<L> && detail::point_returns_scalar<L>())
    integrand_ = detail::point_function(l);
  return *this;
}

template <class G>
Phase& Phase::integral_constraint(const std::string& name, G g, double lower, double upper) {
  static_assert(
      detail::point_callable<G>,
      "integral_constraint(name, g, lower, upper): g takes (x, u, t) or (x, u, p, t) and returns the "
      "integrand");
  static_assert(!detail::point_callable<G> || detail::point_returns_scalar<G>(),
                "integral_constraint(name, g, lower, upper): g must return the integrand, one scalar");
  if constexpr (detail::point_callable<G> && detail::point_returns_scalar<G>())
    integrals_.push_back({name, detail::point_function(g), lower, upper});
  return *this;
}

template <class G>
Phase& Phase::initial_point(const std::string& name, G g, double lower, double upper) {
  static_assert(
      detail::point_callable<G>,
      "initial_point(name, g, lower, upper): g takes (x, u, t) or (x, u, p, t) and returns its value");
  static_assert(!detail::point_callable<G> || detail::point_returns_scalar<G>(),
                "initial_point(name, g, lower, upper): g must return its value, one scalar");
  if constexpr (detail::point_callable<G> && detail::point_returns_scalar<G>())
    end_points_.push_back({name, detail::point_function(g), lower, upper, Ends::initial});
  return *this;
}

template <class G>
Phase& Phase::final_point(const std::string& name, G g, double lower, double upper) {
  static_assert(
      detail::point_callable<G>,
      "final_point(name, g, lower, upper): g takes (x, u, t) or (x, u, p, t) and returns its value");
  static_assert(!detail::point_callable<G> || detail::point_returns_scalar<G>(),
                "final_point(name, g, lower, upper): g must return its value, one scalar");
  if constexpr (detail::point_callable<G> && detail::point_returns_scalar<G>())
    end_points_.push_back({name, detail::point_function(g), lower, upper, Ends::final});
  return *this;
}

namespace detail {
template <class G>
inline constexpr bool end_callable = end_with_p<G> || end_without_p<G>;
// A scalar function g(x, t) or g(x, t, p) of one end's z = [x, t, p].
template <class G>
FunctionFactory end_function(G g) {
  return [g](int nx, int, int np) {
    auto f = [g, nx](const auto* z, auto* out) { out[0] = call_end(g, z, z[nx], z + nx + 1); };
    return make_autodiff(f, nx + 1 + np, 1);
  };
}
}  // namespace detail

template <class G>
Phase& Phase::initial(const std::string& name, G g, double lower, double upper) {
  static_assert(detail::end_callable<G>,
                "initial(name, g, lower, upper): g takes (x, t) or (x, t, p) and returns its value");
  static_assert(!detail::end_callable<G> || detail::end_returns_scalar<G>(),
                "initial(name, g, lower, upper): g must return its value, one scalar");
  if constexpr (detail::end_callable<G> && detail::end_returns_scalar<G>())
    boundary_.push_back({name, detail::end_function(g), lower, upper, Ends::initial});
  return *this;
}

template <class G>
Phase& Phase::final(const std::string& name, G g, double lower, double upper) {
  static_assert(detail::end_callable<G>,
                "final(name, g, lower, upper): g takes (x, t) or (x, t, p) and returns its value");
  static_assert(!detail::end_callable<G> || detail::end_returns_scalar<G>(),
                "final(name, g, lower, upper): g must return its value, one scalar");
  if constexpr (detail::end_callable<G> && detail::end_returns_scalar<G>())
    boundary_.push_back({name, detail::end_function(g), lower, upper, Ends::final});
  return *this;
}

template <class G>
Phase& Phase::boundary(const std::string& name, G g, double lower, double upper) {
  constexpr bool callable = detail::both_ends_with_p<G> || detail::both_ends_without_p<G>;
  static_assert(callable,
                "boundary(name, g, lower, upper): g takes (x0, t0, xf, tf) or (x0, t0, xf, tf, p) and "
                "returns its value");
  static_assert(!callable || detail::both_ends_return_scalar<G>(),
                "boundary(name, g, lower, upper): g must return its value, one scalar");
  if constexpr (callable && detail::both_ends_return_scalar<G>())
    boundary_.push_back({name,
                         [g](int nx, int, int np) {
                           auto f = [g, nx](const auto* z, auto* out) {
                             out[0] = detail::call_boundary(g, z, z[nx], z + nx + 1, z[2 * nx + 1],
                                                            z + 2 * nx + 2);
                           };
                           return make_autodiff(f, 2 * nx + 2 + np, 1);
                         },
                         lower, upper});
  return *this;
}

}  // namespace lobatto
