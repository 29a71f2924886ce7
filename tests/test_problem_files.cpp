// Problem files (docs/problem-format.md): every malformed document refused with a message naming
// the field; the Python examples' files (python/examples/*.lobatto.json, written by the package
// and checked against it by python/tests) reach the same optima as the compiled problems they
// restate, on every transcription with Ipopt and on one mesh with NLopt and Ceres. The files are
// registered here, so tests/test_derivatives.cpp checks their derivatives like every problem's.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "framework/errors.h"
#include "framework/problem_file.h"
#include "framework/solve.h"
#include "tests/test_support.h"

using namespace lobatto;
using nlohmann::json;

namespace {

const std::string kExamples = std::string(LOBATTO_SOURCE_DIR) + "/python/examples";

// The example files, registered before the tests are listed (so that the derivative tests,
// which run every registered problem, include them).
const std::vector<std::string>& example_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> r;
    for (const char* f : {"brachistochrone", "orbit_raising", "orbit_raising_two_phase", "bryson_denham",
                          "double_integrator"}) {
      const std::string path = kExamples + "/" + f + ".lobatto.json";
      try {
        r.push_back(register_problem_file(path));
      } catch (const InputError&) {
        r.push_back("");  // ExampleFilesAreRegistered says which
      }
    }
    return r;
  }();
  return names;
}
const bool kRegistered = !example_names().empty();

TEST(ProblemFiles, ExampleFilesAreRegistered) {
  ASSERT_TRUE(kRegistered);
  for (const auto& n : example_names())
    EXPECT_FALSE(n.empty()) << "an example file in " << kExamples << " did not load";
}

// A small document to break in the error tests: the double integrator of the tutorial.
json small_problem() {
  return json::parse(R"({
    "format": "lobatto-problem/1", "name": "cart", "description": "rest to rest",
    "settings": [{"name": "distance", "default": "4", "description": "L"}],
    "phases": [{
      "name": "move",
      "states": [{"name": "x", "lower": null, "upper": null}, {"name": "v", "lower": -2, "upper": 2}],
      "controls": [{"name": "u", "lower": -10, "upper": 10}],
      "initial_time": {"lower": 0, "upper": 0},
      "final_time": {"lower": 0.1, "upper": 100, "guess": 4},
      "initial": {"lower": [0, 0], "upper": [0, 0]},
      "final": {"lower": [{"nodes": [["s", "distance"]], "outputs": [0]}, 0],
                "upper": [{"nodes": [["s", "distance"]], "outputs": [0]}, 0]},
      "dynamics": {"nodes": [["x", 1], ["u", 0]], "outputs": [0, 1]},
      "path": [{"name": "speed limit", "function": {"nodes": [["x", 1]], "outputs": [0]}, "lower": -1, "upper": 1}],
      "integral_cost": {"nodes": [["u", 0], ["c", 0.5], ["mul", 1, 0], ["mul", 2, 0]], "outputs": [3]},
      "segments": 20
    }],
    "objective": {"sense": "minimize", "mayer": {"nodes": [["tf", 0]], "outputs": [0]}}
  })");
}

std::string load_error(const json& doc) {
  try {
    problem_info_from_json(doc, "doc");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

#define EXPECT_REFUSED(doc, text) EXPECT_NE(load_error(doc).find(text), std::string::npos) << load_error(doc)

TEST(ProblemFiles, TheSmallProblemSolvesToTheClosedForm) {
  const ProblemInfo info = problem_info_from_json(small_problem(), "doc");
  Settings s(info.settings);
  const Problem p = info.make(s);
  const SolveOutcome o = test::solve_with(p, "hermite-simpson");
  ASSERT_TRUE(o.converged()) << o.result.message;
  EXPECT_NEAR(o.objective, 4.0 + 4.0 * std::sqrt(2.0) / 3.0, 1e-3);  // J* = L / vmax + (4 sqrt 2 / 3) vmax
  s.set("distance", "6");
  const SolveOutcome six = test::solve_with(info.make(s), "hermite-simpson");
  ASSERT_TRUE(six.converged());
  EXPECT_NEAR(six.objective, 6.0 + 4.0 * std::sqrt(2.0) / 3.0, 1e-3);  // a bound that is a setting follows it
}

TEST(ProblemFiles, MalformedDocumentsAreRefusedNamingTheField) {
  EXPECT_REFUSED(json::array(), "must be a JSON object");
  json d = small_problem();
  d["format"] = "lobatto-problem/2";
  EXPECT_REFUSED(d, "'lobatto-problem/2' is not a version this lobatto reads");
  d["format"] = "lobatto-solution/1";
  EXPECT_REFUSED(d, "not a lobatto problem file");
  d = small_problem();
  d.erase("objective");
  EXPECT_REFUSED(d, "has no 'objective'");
  d = small_problem();
  d["phases"][0]["states"][1]["lower"] = "low";
  EXPECT_REFUSED(d, "phases[0].states[1].lower: must be a number, null or a graph");
  d = small_problem();
  d["phases"][0]["dynamics"]["nodes"][1] = json::parse(R"(["sine", 0])");
  EXPECT_REFUSED(d, "phases[0].dynamics.nodes[1]: unknown operation 'sine'");
  d = small_problem();
  d["phases"][0]["integral_cost"]["nodes"][2] = json::parse(R"(["mul", 3, 0])");
  EXPECT_REFUSED(d, "is not an earlier node");
  d = small_problem();
  d["phases"][0]["dynamics"]["outputs"] = json::parse("[0]");
  EXPECT_REFUSED(d, "phase 'move' dynamics must have 2 outputs, got 1");
  d = small_problem();
  d["phases"][0]["integral_cost"]["nodes"][1] = json::parse(R"(["mul", 0])");
  EXPECT_REFUSED(d, "'mul' takes 2 arguments, got 1");
  d = small_problem();
  d["phases"][0]["dynamics"]["nodes"][0] = json::parse(R"(["x", 2])");
  EXPECT_REFUSED(d, "state 2 is out of range (phase 'move' has 2)");
  d = small_problem();
  d["phases"][0]["boundary"] = json::parse(
      R"([{"name": "end", "ends": "final", "function": {"nodes": [["u", 0]], "outputs": [0]}, "lower": 0, "upper": 0}])");
  EXPECT_REFUSED(d, "phase 'move' boundary function 'end' may read xf and tf");
  d["phases"][0]["boundary"][0]["function"]["nodes"][0] = json::parse(R"(["x0", 0])");
  EXPECT_REFUSED(d, "is not of its phase's final point");
  d["phases"][0]["boundary"][0]["ends"] = "middle";
  EXPECT_REFUSED(d, "must be initial, final or both");
  d = small_problem();
  d["phases"][0]["path"][0]["function"]["nodes"][0] = json::parse(R"(["s", "vmax"])");
  EXPECT_REFUSED(d, "unknown setting 'vmax'; declared: distance");
  d = small_problem();
  d["links"] = json::parse(R"([{"name": "l", "from": "move", "to": "stop",
      "function": {"nodes": [["c", 0]], "outputs": [0]}, "lower": [0], "upper": [0]}])");
  EXPECT_REFUSED(d, "links[0].to: unknown phase 'stop'; phases: move");
  d = small_problem();
  d["phases"][0]["final_time"]["lower"] = 200;
  EXPECT_REFUSED(d, "final time bounds are crossed");  // a builder check, at load time
  d = small_problem();
  d["phases"][0]["initial"]["lower"] = json::parse("[0]");
  EXPECT_REFUSED(d, "phases[0].initial.lower: must have 2 entries, got 1");
  d = small_problem();
  d["objective"]["sense"] = "best";
  EXPECT_REFUSED(d, "must be minimize or maximize");
  d = small_problem();
  d["objective"]["mayer"]["nodes"][0] = json::parse(R"(["x", 0])");
  EXPECT_REFUSED(d, "the objective may read x0, t0, xf, tf, u0, uf of any phase");
  d = small_problem();
  d["phases"][0]["guess"] = json::parse(R"({"time": [0, 1], "states": [[0, 0]], "controls": [[0], [0]]})");
  EXPECT_REFUSED(d, "one entry per point");
}

TEST(ProblemFiles, ChecksOnTheSettingsRefuseBeforeAnySolve) {
  json d = small_problem();
  d["checks"] = json::parse(
      R"([{"message": "setting 'distance' must be at least 1", "value": {"nodes": [["s", "distance"]],
      "outputs": [0]}, "lower": 1, "upper": null}])");
  const ProblemInfo info = problem_info_from_json(d, "doc");
  Settings s(info.settings);
  s.set("distance", "0.5");
  try {
    info.make(s);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "setting 'distance' must be at least 1 (got 0.5)");
  }
  s.set("distance", "1");
  EXPECT_NO_THROW(info.make(s));
  d["checks"][0]["lower"] = 5;  // the defaults themselves fail: refused when the file is read
  EXPECT_REFUSED(d, "setting 'distance' must be at least 1 (got 4)");
}

TEST(ProblemFiles, ParameterScalesAndAMissingPublishedValue) {
  json d = small_problem();
  d["parameters"] = json::parse(R"([{"name": "T", "lower": 0, "upper": 10, "guess": 4, "scale": 2.5}])");
  d["published_optimum"] = json::parse(R"({"value": null, "source": "none here"})");
  const ProblemInfo info = problem_info_from_json(d, "doc");
  const Problem p = info.make(Settings(info.settings));
  ASSERT_EQ(p.parameters().size(), 1u);
  EXPECT_EQ(p.parameters()[0].scale, 2.5);
  EXPECT_FALSE(p.published_value().has_value());
  d["phases"][0].erase("final_time");
  EXPECT_REFUSED(d, "phases[0]: has no 'final_time'");
}

TEST(ProblemFiles, UnitsOfStatesControlsAndTimeAreRead) {
  json d = small_problem();
  d["phases"][0]["time_unit"] = "s";
  d["phases"][0]["states"][0]["unit"] = "m";
  const ProblemInfo info = problem_info_from_json(d, "doc");
  const Problem p = info.make(Settings(info.settings));
  EXPECT_EQ(p.phase(0).time_unit(), "s");
  EXPECT_EQ(p.phase(0).state_specs()[0].unit, "m");
  EXPECT_EQ(p.phase(0).control_specs()[0].unit, "");
  d["phases"][0]["states"][0]["unit"] = 3;
  EXPECT_THROW(problem_info_from_json(d, "doc"), InputError);
}

TEST(ProblemFiles, ACompiledInNameIsRefusedAndALaterFileReplacesAnEarlierOne) {
  json d = small_problem();
  d["name"] = "brachistochrone";
  EXPECT_THROW(register_problem_json(d.dump(), "doc"), InputError);
  d["name"] = "cart-replaced";
  EXPECT_EQ(register_problem_json(d.dump(), "doc"), "cart-replaced");
  d["phases"][0]["segments"] = 7;
  register_problem_json(d.dump(), "doc");
  SolveRequest r;
  r.problem = "cart-replaced";
  EXPECT_EQ(build_problem(r).phase(0).num_segments(), 7);
  EXPECT_THROW(register_problem_json("{not json", "doc"), InputError);
  EXPECT_THROW(register_problem_file("/nonexistent/x.lobatto.json"), InputError);
  EXPECT_EQ(resolve_problem("orbit-raising"), "orbit-raising");
}

// ----- the Python examples against the compiled problems they restate -----

// problems/orbit_raising's dynamics, for the two-phase form below.
struct OrbitRaising {
  template <class T>
  void operator()(const T* x, const T* u, const T& t, T* dx) const {
    const T &r = x[0], &vr = x[2], &vt = x[3];
    const T a = 0.1405 / (1.0 - 0.0749 * t);
    dx[0] = vr;
    dx[1] = vt / r;
    dx[2] = vt * vt / r - 1.0 / (r * r) + a * u[0];
    dx[3] = -vr * vt / r + a * u[1];
  }
};

// The orbit raising in two phases of 20 segments split at tf/2 (the nodes of the 40-segment single
// phase), linked by continuity of r, theta, vr, the angular momentum r vt, and time: what
// python/examples/orbit_raising_two_phase.py states, in C++.
Problem two_phase_orbit_raising(int segments_each) {
  const double tf = 3.32;
  auto transfer = [&](const std::string& name, int first_point, int last_point) {
    Phase ph(name, OrbitRaising{});
    ph.states({{"r", 0.5, 5}, {"theta", -1, 20}, {"vr", -5, 5}, {"vt", -5, 5}})
        .controls({{"u1", -1.1, 1.1}, {"u2", -1.1, 1.1}})
        .path(
            "unit thrust", [](auto, auto u, auto) { return u[0] * u[0] + u[1] * u[1]; }, 1, 1)
        .segments(segments_each);
    PhaseTrajectory g;
    g.name = name;
    for (int k = first_point; k <= last_point; ++k) {
      const double t = tf * k / 10.0, r = 1.0 + 0.5 * k / 10.0;
      g.time.push_back(t);
      g.states.push_back({r, t, 0.0, 1.0 / std::sqrt(r)});
      g.controls.push_back({0.0, 1.0});
    }
    ph.guess(g);
    return ph;
  };
  Phase first = transfer("first", 0, 5);
  first.time(0.0, tf / 2).initial({1, 0, 0, 1});
  Phase second = transfer("second", 5, 10);
  second.initial_time(0.0, tf, tf / 2)
      .final_time(tf, tf)
      .final(
          "circular", [](auto x, auto) { return x[3] - 1.0 / sqrt(x[0]); }, 0, 0)
      .final_state("vr", 0);
  Problem p;
  p.add(std::move(first)).add(std::move(second));
  p.link(
      "first", "second", "junction", 5,
      [](const auto* xa, const auto& ta, const auto* xb, const auto& tb, const auto*, auto* out) {
        out[0] = xb[0] - xa[0];
        out[1] = xb[1] - xa[1];
        out[2] = xb[2] - xa[2];
        out[3] = xb[0] * xb[3] - xa[0] * xa[3];
        out[4] = tb - ta;
      },
      std::vector<double>(5, 0.0), std::vector<double>(5, 0.0));
  p.maximize(final_value("second", "r"));
  return p;
}

struct Pair {
  std::string file, compiled;  // the file's problem name; a registered name, or "" for the two-phase one
};
void PrintTo(const Pair& p, std::ostream* os) { *os << p.file; }

class PythonExample : public ::testing::TestWithParam<std::tuple<Pair, std::string>> {};

// One side of a pair: a registered problem (a file's or a compiled one) by name.
SolveOutcome solve_pair_side(const std::string& name, const std::string& transcription,
                             const std::string& solver, std::vector<int> segments) {
  return test::solve_named(name, transcription, std::move(segments), false, solver);
}

SolveOutcome solve_compiled(const Pair& p, const std::string& transcription, const std::string& solver,
                            std::vector<int> segments) {
  if (!p.compiled.empty()) return solve_pair_side(p.compiled, transcription, solver, segments);
  SolveRequest r;
  r.problem = "orbit-raising-two-phase (C++)";
  r.transcription = transcription;
  r.solver = solver;
  r.verify = false;
  r.solver_options.quiet = true;
  return solve(two_phase_orbit_raising(segments.empty() ? 20 : segments[0]), r);
}

// Same mesh, same optimum, to 1e-6 relative: the graph-evaluated problem is the same NLP.
TEST_P(PythonExample, ReachesTheOptimumOfTheCompiledProblem) {
  const auto& [pair, transcription] = GetParam();
  ASSERT_TRUE(kRegistered);
  const SolveOutcome file = solve_pair_side(pair.file, transcription, "ipopt", {});
  const SolveOutcome compiled = solve_compiled(pair, transcription, "ipopt", {});
  ASSERT_TRUE(file.converged()) << file.result.message;
  ASSERT_TRUE(compiled.converged()) << compiled.result.message;
  // The double integrator's final time is a parameter tied to it by one more constraint.
  const int extra = pair.file == "double-integrator-py" ? 1 : 0;
  EXPECT_EQ(file.variables, compiled.variables + extra);
  EXPECT_EQ(file.constraints, compiled.constraints + extra);
  EXPECT_NEAR(file.objective, compiled.objective, 1e-6 * std::abs(compiled.objective))
      << pair.file << " " << transcription << ": " << file.objective << " vs " << compiled.objective;
}

// NLopt and Ceres on one small mesh each (both sides on it).
class PythonExampleOtherBackEnds : public ::testing::TestWithParam<Pair> {};

TEST_P(PythonExampleOtherBackEnds, ReachTheSameOptimum) {
  const Pair& pair = GetParam();
  ASSERT_TRUE(kRegistered);
  for (const std::string solver : {"nlopt", "ceres"}) {
    const std::vector<int> segments = {pair.file == "orbit-raising-two-phase-py" ? 5 : 10};
    const SolveOutcome file = solve_pair_side(pair.file, "hermite-simpson", solver, segments);
    const SolveOutcome compiled = solve_compiled(pair, "hermite-simpson", solver, segments);
    ASSERT_TRUE(compiled.converged()) << solver << ": " << compiled.result.message;
    ASSERT_TRUE(file.converged()) << solver << ": " << file.result.message;
    EXPECT_NEAR(file.objective, compiled.objective, 1e-6 * std::abs(compiled.objective))
        << pair.file << " " << solver << ": " << file.objective << " vs " << compiled.objective;
  }
}

const Pair kPairs[] = {{"brachistochrone-py", "brachistochrone"},
                       {"orbit-raising-py", "orbit-raising"},
                       {"orbit-raising-two-phase-py", ""},
                       {"bryson-denham-py", "bryson-denham"},
                       {"double-integrator-py", "double-integrator"}};

std::string pair_name(const Pair& p) {
  std::string n = p.file;
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(HermiteSimpson, PythonExampleOtherBackEnds, ::testing::ValuesIn(kPairs),
                         [](const auto& info) { return pair_name(info.param); });

INSTANTIATE_TEST_SUITE_P(AllTranscriptions, PythonExample,
                         ::testing::Combine(::testing::ValuesIn(kPairs),
                                            ::testing::Values("trapezoid", "hermite-simpson",
                                                              "gauss-lobatto-7")),
                         [](const auto& info) {
                           std::string t = std::get<1>(info.param);
                           for (char& c : t)
                             if (c == '-') c = '_';
                           return pair_name(std::get<0>(info.param)) + "_" + t;
                         });

}  // namespace
