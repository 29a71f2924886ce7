// The flagship: Herman & Conway's Earth-moon transfer against Table 1, and the properties the
// model must have (transcriptions agree, the switch point is a coordinate choice, any final
// inclination in one step).
#include <gtest/gtest.h>

#include <cmath>

#include "framework/errors.h"
#include "tests/test_support.h"

using namespace lobatto;

namespace {

SolveOutcome lunar(const std::string& c, std::vector<std::pair<std::string, std::string>> settings = {},
                   std::string transcription = "", std::vector<int> segments = {}, bool verify = false) {
  SolveRequest r;
  r.problem = "lunar-transfer";
  r.case_name = c;
  r.settings = std::move(settings);
  r.transcription = std::move(transcription);
  r.segments = std::move(segments);
  r.verify = verify;
  r.solver_options.quiet = true;
  return solve(r);
}

double tof(const SolveOutcome& o) { return o.summary.at("tof_days").get<double>(); }

struct TableRow {
  std::string name;
  double mass_percent, tof_days;
};
void PrintTo(const TableRow& c, std::ostream* os) { *os << "case " << c.name; }

class Table1 : public ::testing::TestWithParam<TableRow> {};

// On the default mesh (gauss-lobatto-7, 40 + 30 graded segments): TOF within 1% of Table 1,
// final/initial mass within 0.2 percentage points, the departure on the paper's branch, and a
// re-integration that reproduces the final semimajor axis to 1e-4 relative.
TEST_P(Table1, DefaultMeshReproducesThePaper) {
  const TableRow row = GetParam();
  const auto o = lunar(row.name, {}, "", {}, true);
  ASSERT_EQ(o.result.status, SolveStatus::optimal) << o.result.message;
  const double t = tof(o), mass = 100 * o.summary.at("mass_ratio").get<double>();
  const double dep = o.summary.at("departure_days_after_perigee").get<double>();
  std::printf(
      "case %s: TOF %.4f d (paper %.2f, %+.2f%%), mass %.2f%% (paper %.1f), departure %.3f d, %d "
      "iterations\n",
      row.name.c_str(), t, row.tof_days, 100 * (t / row.tof_days - 1), mass, row.mass_percent, dep,
      o.result.iterations);
  EXPECT_NEAR(t, row.tof_days, 0.01 * row.tof_days);
  EXPECT_NEAR(mass, row.mass_percent, 0.2);
  EXPECT_GT(dep, 4.0);  // the best branch, about 5 days after perigee (the paper: 5.286 for A)
  EXPECT_LT(dep, 7.0);
  ASSERT_EQ(o.verification.size(), 2u);
  const double a_final = o.trajectory.phases[1].states.back()[0];
  EXPECT_LT(o.verification[1].final_error[0] / a_final, 1e-4);
  EXPECT_NEAR(o.objective, t, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Cases, Table1,
                         ::testing::Values(TableRow{"A", 94.2, 33.54}, TableRow{"B", 94.3, 33.32},
                                           TableRow{"C", 88.7, 32.67}, TableRow{"D", 94.6, 31.15}),
                         [](const auto& info) { return info.param.name; });

TEST(LunarTransfer, ConvergesOnThePapersMesh) {
  // 20 departure and 10 arrival segments, uniform in time, as in the paper.
  const auto o = lunar("A", {{"mesh_grading", "0"}}, "gauss-lobatto-7", {20, 10}, true);
  ASSERT_EQ(o.result.status, SolveStatus::optimal);
  std::printf("paper mesh: TOF %.4f d, max a error on re-integration: departure %.2e, arrival %.2e\n", tof(o),
              o.verification[0].max_error[0], o.verification[1].max_error[0]);
  EXPECT_NEAR(tof(o), 33.54, 0.01 * 33.54);
}

// radau on its default mesh (30 + 20 graded segments of degree 9) from the default guess: case
// A's TOF within 1e-5 d of the resolved 33.710373 d and the final a re-integrated to 1e-6
// relative in both phases; cases B-D at gauss-lobatto-7's optimum (to 1e-4 d).
TEST(LunarTransfer, RadauReachesTheResolvedOptimaOnItsDefaultMesh) {
  for (const std::string c : {"A", "B", "C", "D"}) {
    const auto o = lunar(c, {}, "radau", {}, true);
    ASSERT_EQ(o.result.status, SolveStatus::optimal) << c << ": " << o.result.message;
    ASSERT_EQ(o.verification.size(), 2u);
    const double gl7 = c == "A" ? 33.710373 : tof(lunar(c, {}, "gauss-lobatto-7"));
    std::printf(
        "case %s radau: TOF %.7f d (gauss-lobatto-7 %.7f), final a errors %.1e %.1e, %d iterations\n",
        c.c_str(), tof(o), gl7, o.verification[0].final_error[0] / o.trajectory.phases[0].states.back()[0],
        o.verification[1].final_error[0] / o.trajectory.phases[1].states.back()[0], o.result.iterations);
    EXPECT_NEAR(tof(o), gl7, c == "A" ? 1e-5 : 1e-4) << c;
    for (int ip = 0; ip < 2 && c == "A"; ++ip)
      EXPECT_LT(o.verification[ip].final_error[0] / o.trajectory.phases[ip].states.back()[0], 1e-6) << ip;
  }
}

TEST(LunarTransfer, TranscriptionsAgreeOnTheirDefaultMeshes) {
  const double gl7 = tof(lunar("A", {}, "gauss-lobatto-7"));
  const double hs = tof(lunar("A", {}, "hermite-simpson"));
  const double tr = tof(lunar("A", {}, "trapezoid"));
  std::printf("TOF: gauss-lobatto-7 %.5f, hermite-simpson %.5f, trapezoid %.5f\n", gl7, hs, tr);
  EXPECT_NEAR(hs, gl7, 1e-3 * gl7);
  EXPECT_NEAR(tr, gl7, 1e-3 * gl7);
}

// Three-body gravity in both phases makes the switch point a coordinate choice; exactly so
// only with the consistent ephemeris (the moon's orbit about mu_E + mu_M).
TEST(LunarTransfer, SwitchRadiusIsACoordinateChoice) {
  const std::vector<int> mesh = {60, 45};  // fine enough for a 30 R_M switch
  for (const std::string eph : {"paper", "consistent"}) {
    const double base = tof(lunar("A", {{"ephemeris", eph}}, "", mesh));
    for (const std::string sr : {"20", "30"}) {
      const double t = tof(lunar("A", {{"ephemeris", eph}, {"switch_radius", sr}}, "", mesh));
      const double rel = std::abs(t / base - 1);
      std::printf("ephemeris %s, switch %s R_M: TOF %.5f vs %.5f (%.4f%%)\n", eph.c_str(), sr.c_str(), t,
                  base, 100 * rel);
      EXPECT_LT(rel, eph == "paper" ? 1e-3 : 1e-4);
    }
  }
}

TEST(LunarTransfer, AnyFinalInclinationInOneStep) {
  for (const std::string inc : {"0", "45", "90"}) {
    const auto o = lunar("A", {{"final_inclination", inc}});
    EXPECT_EQ(o.result.status, SolveStatus::optimal) << inc;
    const double got = o.summary.at("final_orbit").at("inclination_deg").get<double>();
    std::printf("final inclination %s: TOF %.4f d, mass %.4f\n", inc.c_str(), tof(o),
                o.summary.at("mass_ratio").get<double>());
    EXPECT_NEAR(got, std::stod(inc), 1e-6);
  }
}

TEST(LunarTransfer, UnitVectorControlsGiveTheSameOptimum) {
  const double angles = tof(lunar("A"));
  const double unit = tof(lunar("A", {{"control", "unit-vector"}}));
  EXPECT_NEAR(unit, angles, 1e-5 * angles);
}

TEST(LunarTransfer, InvalidSettingsAreRefused) {
  for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{{"isp", "0"},
                                                                             {"final_radius", "0.5"},
                                                                             {"initial_radius", "0.9"},
                                                                             {"final_inclination", "181"},
                                                                             {"initial_inclination", "-1"},
                                                                             {"ephemeris", "de430"},
                                                                             {"control", "quaternion"}}) {
    SolveRequest r;
    r.problem = "lunar-transfer";
    r.settings = {{k, v}};
    EXPECT_THROW(build_problem(r), InputError) << k << "=" << v;
  }
}

// The default mesh keeps its resolution per revolution: lower thrust (longer spirals) and a
// lower final orbit get more segments; cases A-D keep the registered 40+30; explicit
// --segments are used as given.
TEST(LunarTransfer, DefaultMeshScalesWithTheRevolutions) {
  auto segments = [](std::vector<std::pair<std::string, std::string>> settings, std::vector<int> given = {}) {
    SolveRequest r;
    r.problem = "lunar-transfer";
    r.case_name = "A";
    r.settings = std::move(settings);
    r.segments = std::move(given);
    const Problem p = build_problem(r);
    return std::vector<int>{p.phase(0).num_segments(), p.phase(1).num_segments()};
  };
  EXPECT_EQ(segments({}), (std::vector<int>{40, 30}));
  for (const char* c : {"C", "D"}) {
    SolveRequest r;
    r.problem = "lunar-transfer";
    r.case_name = c;
    const Problem p = build_problem(r);
    EXPECT_EQ(p.phase(0).num_segments(), 40) << c;
    EXPECT_EQ(p.phase(1).num_segments(), 30) << c;
  }
  const auto slow = segments({{"gamma0", "5e-5"}, {"final_radius", "1.5"}});
  EXPECT_GE(slow[0], 70);  // ~2x the revolutions about the Earth
  EXPECT_GE(slow[1], 90);  // ~3.6x about the moon
  EXPECT_EQ(segments({{"gamma0", "2e-4"}}), (std::vector<int>{40, 30}));  // shorter: never fewer
  EXPECT_EQ(segments({{"gamma0", "5e-5"}}, {10, 5}), (std::vector<int>{10, 5}));
}

// From the default guess at Isp 2000 s, 1.5 R_M, Gamma0 = 5e-5 the descent runs the departure into
// its window's lower bound 0, where Ipopt stalls (its dual infeasibility 1e15 and beyond, seconds
// an iteration). The driver's watch stops that solve a few iterations into the stall, and the
// shift a period later converges (TOF 68.36 days). Without the watch the first solve would run
// until max_cpu_time, and the message would not say where it was stopped.
TEST(LunarTransfer, AStallAgainstTheDepartureWindowIsStoppedAndShifted) {
  SolveRequest r;
  r.problem = "lunar-transfer";
  r.case_name = "A";
  r.settings = {{"isp", "2000"}, {"final_radius", "1.5"}, {"initial_inclination", "0"}, {"gamma0", "5e-5"}};
  r.verify = false;
  r.solver_options.quiet = true;
  r.solver_options.values = {{"max_cpu_time", "60"}};
  const SolveOutcome o = solve(r);
  ASSERT_TRUE(o.converged()) << o.result.message;
  EXPECT_NE(o.result.message.find(
                "the initial time of earth-departure on its lower bound 0: shifted a period later"),
            std::string::npos)
      << o.result.message;
  EXPECT_NE(o.result.message.find("(stalled there, stopped at iteration "), std::string::npos)
      << o.result.message;
  EXPECT_LT(o.result.iterations, 400);
  EXPECT_NEAR(tof(o), 68.36, 0.01);
}

// Each phase's "forward in time" row (tf - t0 >= 0) is in the NLP and inactive at case A's optimum:
// a phase run backwards satisfies collocation too, and a minimum-time solve could end there.
TEST(LunarTransfer, EachPhaseRunsForwardInTime) {
  const SolveOutcome o = lunar("A");
  ASSERT_TRUE(o.converged()) << o.result.message;
  int rows = 0;
  for (const auto& m : o.multipliers)
    if (m.name.find("forward in time") != std::string::npos) {
      ++rows;
      EXPECT_NEAR(m.value, 0.0, 1e-6) << m.name;  // inactive
    }
  EXPECT_EQ(rows, 2);
  for (const auto& p : o.trajectory.phases) EXPECT_GT(p.time.back() - p.time.front(), 1.0) << p.name;
}

}  // namespace
