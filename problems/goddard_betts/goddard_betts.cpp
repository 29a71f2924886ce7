// The Goddard rocket in the form of Betts (2010, Example 4.9), as in yapss'
// examples goddard_problem_1_phase / goddard_problem_3_phase: a vertical ascent through an
// exponential atmosphere in uniform gravity; maximise the final altitude h(tf), the mass burnt
// from 3 to 1 slug, final time free.
//   h' = v,  v' = (T - sigma v^2 exp(-h / h0)) / m - g,  m' = -T / c,
//   0 <= T <= T_max;  h(0) = v(0) = 0, m(0) = 3, m(tf) = 1.
// T_max = 193.044 lbf (= 2 m0 g), as yapss codes it; Dymos' goddard_rocket_problem uses 200 lbf
// (setting thrust_max), which is where its 18745 ft comes from.
#include "framework/errors.h"
#include "framework/problem_registry.h"
#include "framework/propagate.h"

namespace lobatto {
namespace {

struct GoddardBetts {
  double g = 32.174;       // ft/s^2
  double T_max = 193.044;  // lbf
  // sigma and c to yapss' digits: the rounded 5.4915e-5 and 1580.9425 of the statement give
  // h(tf) 0.036 ft (2e-6) higher.
  double sigma = 5.49153484923381010e-05;  // slug/ft
  double c = 1580.9425279876559;           // ft/s
  double h0 = 23800.0;                     // ft
  template <class T>
  void operator()(const T* x, const T* u, const T&, T* dx) const {
    const T &h = x[0], &v = x[1], &m = x[2];
    dx[0] = v;
    dx[1] = (u[0] - sigma * v * v * exp(-h / h0)) / m - g;
    dx[2] = -u[0] / c;
  }
};

Problem make_goddard_betts(const Settings& s) {
  GoddardBetts r;
  r.T_max = s.number("thrust_max");
  const double m0 = 3.0, mf = 1.0;
  Phase phase("ascent", r);
  phase
      .states(
          {{"h", 0.0, 30000.0, 0, 0, "ft"}, {"v", 0.0, 5000.0, 0, 0, "ft/s"}, {"m", mf, m0, 0, 0, "slug"}})
      .controls({{"T", 0.0, r.T_max, 0, 0, "lbf"}})
      .time_unit("s")
      .initial_time(0, 0)
      // Full thrust spends the propellant in (m0 - mf) c / T_max = 16.4 s; the optimum is ~43 s.
      .final_time(16.0, 100.0, 40.0)
      .initial({0.0, 0.0, m0})
      .final({kFree, kFree, mf})
      .segments(100);
  // Default guess, propagated: full thrust until the propellant is spent, then a coast to 40 s.
  Problem model;
  model.add(Phase("ascent", r).states({{"h"}, {"v"}, {"m"}}).controls({{"T"}}));
  phase.guess(
      propagate(model, 0, {}, {0.0, 0.0, m0}, 0.0, 40.0, [&r, mf](double, const std::vector<double>& x) {
        return std::vector<double>{x[2] > mf ? r.T_max : 0.0};
      }));
  Problem p;
  p.add(std::move(phase)).maximize(final_value("ascent", "h"));
  if (r.T_max == 193.044)
    p.published_optimum(18550.8718638,
                        "Betts (2010) Example 4.9 via yapss goddard_problem_3_phase (singular arc "
                        "as a phase), h(tf) = 18550.8718638 ft");
  return p;
}

ProblemInfo info() {
  ProblemInfo i;
  i.description = "Goddard rocket, Betts (2010) Ex. 4.9: maximise h(tf), free tf (published 18550.872 ft)";
  i.settings = {
      {"thrust_max", "193.044", "maximum thrust, lbf (Dymos' variant: 200)", SettingDomain::positive()}};
  i.make = make_goddard_betts;
  // The thrust has a singular arc (13.8 s to 22 s): on it the higher-order schemes' interior
  // control points chatter and overshoot h(tf), an error that only halves as the mesh doubles
  // (yapss' one-phase LGL reaches 18565.1). The trapezoid's stays smooth and second order.
  i.default_segments = {
      {"trapezoid", {400}}, {"hermite-simpson", {100}}, {"gauss-lobatto-7", {150}}, {"radau", {100}}};
  // 3x each measured error: trapezoid 1.1e-5, hermite-simpson 3.3e-4, gauss-lobatto-7 8.9e-5,
  // radau 3.8e-4 (the chattering overshoot; halving it doubles the segments and the time).
  // gauss-lobatto-7 on 100 segments ends with a v defect of 1.1e-6 ft/s in the chatter.
  i.library =
      LibraryEntry{.relative = 1e-3,
                   .relative_for = {{"trapezoid", 3.5e-5}, {"gauss-lobatto-7", 3e-4}, {"radau", 1.2e-3}}};
  return i;
}

}  // namespace

LOBATTO_REGISTER_PROBLEM("goddard-betts", "Goddard rocket (Betts 2010), max final altitude, free final time",
                         info);

}  // namespace lobatto
