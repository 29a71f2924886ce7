#include "driver/provenance.h"

#include <ctime>

#include "lobatto_build_info.h"    // generated at configure time (CMakeLists.txt)
#include "lobatto_git_revision.h"  // generated at build time (cmake/GitRevision.cmake)
#include "solvers/solver_registry.h"

namespace lobatto {

namespace {

#define LOBATTO_STRINGIFY_(x) #x
#define LOBATTO_STRINGIFY(x) LOBATTO_STRINGIFY_(x)

// The compiler of this file, which is the compiler of the whole build.
constexpr const char* kCompiler =
#if defined(__clang__)
    "Clang " LOBATTO_STRINGIFY(__clang_major__) "." LOBATTO_STRINGIFY(__clang_minor__) "." LOBATTO_STRINGIFY(
        __clang_patchlevel__);
#elif defined(__GNUC__)
    "GCC " LOBATTO_STRINGIFY(__GNUC__) "." LOBATTO_STRINGIFY(__GNUC_MINOR__) "." LOBATTO_STRINGIFY(
        __GNUC_PATCHLEVEL__);
#else
    "unknown";
#endif

std::vector<std::string>& recorded_command_line() {
  static std::vector<std::string> line;
  return line;
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

std::string solver_version(const std::string& name) {
  try {
    return make_solver(name)->version();
  } catch (const std::exception&) {
    return "";  // not a registered back end (a solution made elsewhere): no version to give
  }
}

}  // namespace

nlohmann::json build_provenance() {
  return {{"lobatto_version", LOBATTO_VERSION}, {"git_commit", LOBATTO_GIT_COMMIT},
          {"git_dirty", LOBATTO_GIT_DIRTY},     {"compiler", kCompiler},
          {"build_type", LOBATTO_BUILD_TYPE},   {"build_flags", LOBATTO_BUILD_FLAGS}};
}

std::string version_line() {
  const std::string commit = LOBATTO_GIT_COMMIT;
  std::string git = commit == "unknown" ? commit : commit.substr(0, 7);
  if (LOBATTO_GIT_DIRTY) git += "-dirty";
  std::string type = LOBATTO_BUILD_TYPE;
  if (type.empty()) type = "no build type";
  return std::string("lobatto ") + LOBATTO_VERSION + " (git " + git + ", " + kCompiler + ", " + type + ")";
}

void set_command_line(int argc, char** argv) { recorded_command_line().assign(argv, argv + argc); }

const std::vector<std::string>& command_line() { return recorded_command_line(); }

nlohmann::json solve_provenance(const std::string& solver_name,
                                const std::map<std::string, std::string>& options_in_force) {
  nlohmann::json j = build_provenance();
  j["solver"] = {{"name", solver_name}, {"version", solver_version(solver_name)}};
  j["solver_options"] = options_in_force;
  j["date"] = utc_now();
  j["command_line"] = command_line();
  return j;
}

}  // namespace lobatto
