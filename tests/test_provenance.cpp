// Provenance (driver/provenance.h): the build's identity, and every back-end option in force,
// defaults included, recorded with each solve and written into solution.json.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "driver/provenance.h"
#include "driver/solution_io.h"
#include "driver/solve.h"
#include "solvers/option_text.h"

using namespace lobatto;

namespace {

SolveOutcome solve_brachistochrone(const std::string& solver,
                                   std::vector<std::pair<std::string, std::string>> options) {
  SolveRequest r;
  r.problem = "brachistochrone";
  r.transcription = "hermite-simpson";
  r.segments = {8};
  r.solver = solver;
  r.verify = false;
  r.solver_options.quiet = true;
  r.solver_options.values = std::move(options);
  return solve(r);
}

// The recorded value of `key` (as a failure, not an exception, when it is missing).
std::string in_force(const SolveOutcome& o, const std::string& key) {
  const auto it = o.result.options_in_force.find(key);
  if (it == o.result.options_in_force.end()) {
    ADD_FAILURE() << "option '" << key << "' not recorded";
    return "";
  }
  return it->second;
}

double number_in_force(const SolveOutcome& o, const std::string& key) {
  const std::string v = in_force(o, key);
  return v.empty() ? -1 : std::stod(v);
}

}  // namespace

TEST(Provenance, BuildIdentity) {
  const nlohmann::json b = build_provenance();
  EXPECT_TRUE(std::regex_match(b.at("lobatto_version").get<std::string>(), std::regex(R"(\d+\.\d+\.\d+)")))
      << b.dump();
  const std::string commit = b.at("git_commit").get<std::string>();
  EXPECT_TRUE(commit == "unknown" || std::regex_match(commit, std::regex("[0-9a-f]{40}"))) << commit;
  EXPECT_TRUE(b.at("git_dirty").is_boolean());
  if (commit == "unknown") {
    EXPECT_FALSE(b.at("git_dirty").get<bool>());
  }
  EXPECT_TRUE(
      std::regex_match(b.at("compiler").get<std::string>(), std::regex(R"((GCC|Clang) \d+\.\d+\.\d+)")))
      << b.dump();
  EXPECT_TRUE(b.at("build_type").is_string());
  EXPECT_TRUE(b.at("build_flags").is_string());

  // lobatto 0.1.0 (git abc1234[-dirty], GCC 12.2.0, Release)
  const std::string line = version_line();
  const std::string git = commit == "unknown" ? commit : commit.substr(0, 7);
  EXPECT_EQ(line, "lobatto " + b["lobatto_version"].get<std::string>() + " (git " + git +
                      (b["git_dirty"].get<bool>() ? "-dirty" : "") + ", " + b["compiler"].get<std::string>() +
                      ", " + b["build_type"].get<std::string>() + ")");
}

TEST(Provenance, OptionNumbersReadBackExactly) {
  EXPECT_EQ(option_text(1e-8), "1e-08");
  EXPECT_EQ(option_text(0.1), "0.1");
  EXPECT_EQ(option_text(3000), "3000");
  for (double v : {1.0 / 3, 2e19, -1e-300, 0.99999999999999989})
    EXPECT_EQ(std::stod(option_text(v)), v) << option_text(v);
}

TEST(Provenance, SolveRecordsDateSolverAndCommandLine) {
  char program[] = "lobatto", command[] = "solve", problem[] = "brachistochrone";
  char* argv[] = {program, command, problem};
  set_command_line(3, argv);
  const nlohmann::json p = solve_provenance("ipopt", {{"tol", "1e-07"}});
  EXPECT_EQ(p.at("command_line"), nlohmann::json({"lobatto", "solve", "brachistochrone"}));
  EXPECT_TRUE(std::regex_match(p.at("date").get<std::string>(),
                               std::regex(R"(20\d\d-[01]\d-[0-3]\dT[0-2]\d:[0-5]\d:[0-6]\dZ)")))
      << p.at("date");
  EXPECT_EQ(p.at("solver").at("name"), "ipopt");
  EXPECT_TRUE(
      std::regex_match(p.at("solver").at("version").get<std::string>(), std::regex(R"(\d+\.\d+\.\d+)")))
      << p.dump();
  EXPECT_EQ(p.at("solver_options"), nlohmann::json({{"tol", "1e-07"}}));
  EXPECT_EQ(p.at("git_commit"), build_provenance().at("git_commit"));
  // A back end that is not registered (a solution made elsewhere) has no version, and no error.
  EXPECT_EQ(solve_provenance("no-such-solver", {}).at("solver").at("version"), "");
  set_command_line(0, argv);
}

TEST(Provenance, IpoptRecordsEveryOptionInForce) {
  const SolveOutcome o = solve_brachistochrone("ipopt", {{"tol", "1e-7"}, {"hessian", "limited-memory"}});
  ASSERT_EQ(o.result.status, SolveStatus::optimal) << o.result.message;
  EXPECT_EQ(number_in_force(o, "tol"), 1e-7);                         // given
  EXPECT_EQ(in_force(o, "hessian_approximation"), "limited-memory");  // given by lobatto's own name
  EXPECT_EQ(in_force(o, "max_iter"), "3000");                         // lobatto's default, not Ipopt's
  EXPECT_EQ(in_force(o, "mu_strategy"), "monotone");                  // Ipopt's default, never set
  EXPECT_EQ(number_in_force(o, "bound_push"), 0.01);                  // likewise, a number
  EXPECT_EQ(in_force(o, "linear_solver"), "mumps");
  EXPECT_GT(o.result.options_in_force.size(), 100u);  // all of Ipopt's registry, not only those set

  // And into solution.json, with the back end's version.
  const nlohmann::json p = solution_json(o).at("provenance");
  EXPECT_EQ(p.at("solver_options").at("mu_strategy"), "monotone");
  EXPECT_EQ(p.at("solver").at("name"), "ipopt");
  EXPECT_FALSE(p.at("solver").at("version").get<std::string>().empty());
  EXPECT_EQ(solution_json(o).at("format"), "lobatto-solution/2");
}

TEST(Provenance, NloptRecordsItsOptionsWithDefaults) {
  const SolveOutcome o = solve_brachistochrone("nlopt", {{"maxeval", "40"}, {"xtol_rel", "1e-9"}});
  EXPECT_EQ(in_force(o, "algorithm"), "LD_SLSQP");
  EXPECT_EQ(in_force(o, "maxeval"), "40");
  EXPECT_EQ(number_in_force(o, "xtol_rel"), 1e-9);
  EXPECT_EQ(number_in_force(o, "ftol_rel"), 1e-12);
  EXPECT_EQ(number_in_force(o, "constraint_tol"), 1e-8);
  EXPECT_EQ(number_in_force(o, "maxtime"), 0);
  EXPECT_EQ(o.result.options_in_force.count("local"), 0u);  // SLSQP takes no local optimizer

  const SolveOutcome a = solve_brachistochrone("nlopt", {{"algorithm", "auglag"}, {"maxeval", "40"}});
  EXPECT_EQ(in_force(a, "algorithm"), "AUGLAG");
  EXPECT_EQ(in_force(a, "local"), "lbfgs");
}

TEST(Provenance, CeresRecordsTheOptionsOfItsMethod) {
  const SolveOutcome s = solve_brachistochrone("ceres", {{"max_inner", "50"}});
  EXPECT_EQ(in_force(s, "method"), "sqp");
  EXPECT_EQ(in_force(s, "max_inner"), "50");
  EXPECT_EQ(in_force(s, "max_outer"), "500");  // sqp's default (al's is 30)
  EXPECT_EQ(number_in_force(s, "qp_penalty"), 1e7);
  EXPECT_EQ(number_in_force(s, "dual_tol"), 1e-6);
  EXPECT_EQ(s.result.options_in_force.count("penalty0"), 0u);  // an al option, not read by sqp

  const SolveOutcome a = solve_brachistochrone("ceres", {{"method", "al"}, {"max_outer", "3"}});
  EXPECT_EQ(in_force(a, "method"), "al");
  EXPECT_EQ(in_force(a, "max_outer"), "3");
  EXPECT_EQ(number_in_force(a, "penalty0"), 10);
  EXPECT_EQ(in_force(a, "objective"), "model");
  EXPECT_EQ(a.result.options_in_force.count("qp_penalty"), 0u);
}
