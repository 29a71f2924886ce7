// Bounded randomized tests of everything that reads user input: solution.json (read_trajectory,
// read_mesh), problem settings, and the `solve` command line. Fixed seeds, a few thousand cases,
// a few seconds. Every input must either be accepted or rejected with lobatto::InputError: no
// crash, no hang, no other exception. An input that ever failed stays below as a regression case.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "apps/cli.h"
#include "framework/errors.h"
#include "framework/settings.h"
#include "framework/solution_io.h"
#include "framework/solve.h"

namespace lobatto {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// stdout and stderr to /dev/null for the scope (Ipopt's banner, the CLI's error messages).
class Quiet {
 public:
  Quiet() {
    std::fflush(stdout);
    std::fflush(stderr);
    out_ = dup(fileno(stdout));
    err_ = dup(fileno(stderr));
    if (!std::freopen("/dev/null", "w", stdout) || !std::freopen("/dev/null", "w", stderr)) std::abort();
  }
  ~Quiet() {
    std::fflush(stdout);
    std::fflush(stderr);
    dup2(out_, fileno(stdout));
    dup2(err_, fileno(stderr));
    close(out_);
    close(err_);
  }
  Quiet(const Quiet&) = delete;
  Quiet& operator=(const Quiet&) = delete;

 private:
  int out_ = -1, err_ = -1;
};

// A deterministic generator (std::mt19937_64 is fully specified; the distributions are not,
// so they are avoided).
struct Rng {
  explicit Rng(uint64_t seed) : g(seed) {}
  std::mt19937_64 g;
  size_t below(size_t n) { return n == 0 ? 0 : static_cast<size_t>(g() % n); }
  bool chance(int percent) { return below(100) < static_cast<size_t>(percent); }
  template <class T>
  const T& pick(const std::vector<T>& v) { return v[below(v.size())]; }
};

std::string random_bytes(Rng& r, size_t max_len) {
  std::string s(r.below(max_len + 1), '\0');
  for (auto& c : s) c = static_cast<char>(r.below(256));
  return s;
}

// Text a parser is likely to trip on: numbers at the edges, separators, nothing at all.
const std::vector<std::string> kNasty = {
    "", " ", "0", "-0", "1", "-1", "2", "3", "10", "1e308", "-1e308", "1e309", "1e-320", "nan", "NaN", "inf",
    "-inf", "0x10", "0x1p3", "2147483647", "2147483648", "-2147483649", "4294967297", "9223372036854775807",
    "9223372036854775808", "99999999999999999999999", "1.5", ".5", "5.", "1e", "e1", "+", "-", "+3", " 3",
    "3 ", "3\n", "true", "false", "yes", "on", "off", "TRUE", "a=b", "=", "==", "=b", "a=", "a==b", "1,2",
    "1,,2", ",", ",1", "1,", "3,-1", "3,0", "1,2,3,4,5,6,7,8,9", "0,5", "1e3", "abc", "\t", std::string(1, '\0'),
    std::string("1\0" "2", 3), std::string(300, '9'), std::string(5000, 'x'), "\xff\xfe", "%s%n", "../..", "/",
    "."};

std::string random_value(Rng& r) {
  switch (r.below(4)) {
    case 0: return random_bytes(r, 12);
    case 1: return r.pick(kNasty) + (r.chance(20) ? r.pick(kNasty) : "");
    default: return r.pick(kNasty);
  }
}

class Fuzz : public ::testing::Test {
 protected:
  // One real solution.json (brachistochrone, 3 segments), written once for the suite.
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("lobatto-fuzz-" + std::to_string(getpid())));
    fs::create_directories(*dir_);
    SolveRequest req;
    req.problem = "brachistochrone";
    req.segments = {3};
    req.verify = false;
    req.solver_options.quiet = true;
    {
      Quiet q;
      write_solution(solve(req), dir_->string());
    }
    std::ifstream f(*dir_ / "solution.json");
    std::stringstream ss;
    ss << f.rdbuf();
    valid_ = new std::string(ss.str());
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*dir_, ec);
    delete dir_;
    delete valid_;
  }

  static std::string write(const std::string& name, const std::string& content) {
    const fs::path p = *dir_ / name;
    std::ofstream(p, std::ios::binary | std::ios::trunc) << content;
    return p.string();
  }

  // Both readers on one file's content: accepted, or InputError; anything else is a failure.
  static void read_both(const std::string& content, const std::string& what) {
    const std::string path = write("case.json", content);
    try {
      const Trajectory t = read_trajectory(path);
      for (const auto& p : t.phases) {
        ASSERT_FALSE(p.time.empty()) << what;
        ASSERT_EQ(p.states.size(), p.time.size()) << what;
        ASSERT_EQ(p.controls.size(), p.time.size()) << what;
        for (const auto& row : p.states) ASSERT_EQ(row.size(), p.state_names.size()) << what;
        for (const auto& row : p.controls) ASSERT_EQ(row.size(), p.control_names.size()) << what;
      }
    } catch (const InputError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << "read_trajectory threw " << typeid(e).name() << ": " << e.what() << "\n" << what;
    }
    try {
      for (const auto& m : read_mesh(path)) ASSERT_FALSE(m.empty()) << what;
    } catch (const InputError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << "read_mesh threw " << typeid(e).name() << ": " << e.what() << "\n" << what;
    }
  }

  static fs::path* dir_;
  static std::string* valid_;
};

fs::path* Fuzz::dir_ = nullptr;
std::string* Fuzz::valid_ = nullptr;

std::string excerpt(const std::string& s) { return s.size() > 400 ? s.substr(0, 400) + "..." : s; }

// A random JSON value of any type, sizes and magnitudes included.
json random_json(Rng& r, int depth = 0) {
  switch (r.below(depth > 2 ? 9 : 12)) {
    case 0: return nullptr;
    case 1: return r.chance(50);
    case 2: return static_cast<int64_t>(r.g());
    case 3: return -static_cast<int64_t>(r.below(1000));
    case 4: return r.pick(std::vector<double>{0.0, -1.0, 1e308, -1e308, 1e-310, 0.5, 3.0, 1e9});
    case 5: return std::numeric_limits<uint64_t>::max();
    case 6: return r.pick(kNasty);
    case 7: return json::array();
    case 8: return json::object();
    case 9: {
      json a = json::array();
      for (size_t i = r.below(4); i > 0; --i) a.push_back(random_json(r, depth + 1));
      return a;
    }
    case 10: {
      json a = json::array();
      for (size_t i = r.below(5); i > 0; --i) a.push_back(r.chance(80) ? json(0.25 * static_cast<double>(i)) : random_json(r, depth + 1));
      return a;
    }
    default: {
      json o = json::object();
      for (size_t i = r.below(3); i > 0; --i) o[r.pick(std::vector<std::string>{"mesh", "time", "name", "x"})] = random_json(r, depth + 1);
      return o;
    }
  }
}

// Every node of a document, as JSON pointers.
void pointers(const json& j, const json::json_pointer& at, std::vector<json::json_pointer>& out) {
  out.push_back(at);
  if (j.is_object())
    for (auto it = j.begin(); it != j.end(); ++it) pointers(*it, at / it.key(), out);
  else if (j.is_array())
    for (size_t i = 0; i < j.size(); ++i) pointers(j[i], at / i, out);
}

// One structural mutation of a solution document: drop a key or element, change a value's type,
// empty or lengthen an array (mismatched lengths).
void mutate(json& doc, Rng& r) {
  std::vector<json::json_pointer> nodes;
  pointers(doc, json::json_pointer(), nodes);
  const json::json_pointer p = r.pick(nodes);
  if (p.empty()) {  // the root itself
    if (r.chance(50)) doc = random_json(r);
    return;
  }
  json& node = doc[p];
  json& parent = doc[p.parent_pointer()];
  switch (r.below(6)) {
    case 0:  // delete
      if (parent.is_object()) parent.erase(p.back());
      else if (parent.is_array()) parent.erase(std::stoul(p.back()));
      break;
    case 1: node = random_json(r); break;
    case 2: if (node.is_array()) node = json::array(); break;
    case 3:  // one element more or fewer
      if (node.is_array() && !node.empty()) {
        if (r.chance(50)) node.erase(node.size() - 1);
        else node.push_back(node.back());
      }
      break;
    case 4:  // numbers to the edges
      if (node.is_number()) node = r.pick(std::vector<double>{-1e308, 1e308, -1.0, 0.0, 1e-300, -0.0});
      else if (node.is_array() && !node.empty()) node[r.below(node.size())] = random_json(r);
      break;
    default:  // a key renamed
      if (node.is_object() && !node.empty()) {
        const std::string k = node.begin().key();
        json v = node[k];
        node.erase(k);
        node[k + "_"] = v;
      }
      break;
  }
}

TEST_F(Fuzz, ValidSolutionReads) {
  const std::string path = write("valid.json", *valid_);
  const Trajectory t = read_trajectory(path);
  ASSERT_EQ(t.phases.size(), 1u);
  const auto mesh = read_mesh(path);
  ASSERT_EQ(mesh.size(), 1u);
  EXPECT_EQ(mesh[0].size(), 3u);
}

TEST_F(Fuzz, SolutionFileBytes) {  // truncated, flipped, inserted and deleted bytes
  Rng r(20260101);
  for (int c = 0; c < 1500; ++c) {
    std::string s = *valid_;
    const int edits = 1 + static_cast<int>(r.below(4));
    for (int e = 0; e < edits && !s.empty(); ++e) switch (r.below(5)) {
        case 0: s.resize(r.below(s.size())); break;
        case 1: s[r.below(s.size())] = static_cast<char>(r.below(256)); break;
        case 2: s[r.below(s.size())] ^= static_cast<char>(1 << r.below(8)); break;
        case 3: s.insert(r.below(s.size()), random_value(r)); break;
        default: s.erase(r.below(s.size()), r.below(40)); break;
      }
    read_both(s, "byte case " + std::to_string(c) + ": " + excerpt(s));
    if (HasFatalFailure()) return;
  }
}

TEST_F(Fuzz, SolutionFileStructure) {  // deleted keys, other types, edge numbers, mismatched lengths
  Rng r(20260102);
  const json valid = json::parse(*valid_);
  for (int c = 0; c < 1500; ++c) {
    json doc = valid;
    const int edits = 1 + static_cast<int>(r.below(3));
    for (int e = 0; e < edits; ++e) mutate(doc, r);
    const std::string s = doc.dump();
    read_both(s, "structure case " + std::to_string(c) + ": " + excerpt(s));
    if (HasFatalFailure()) return;
  }
}

TEST_F(Fuzz, SolutionFileRegressions) {
  json doc = json::parse(*valid_);
  const std::vector<std::string> cases = {
      "", "{", "[]", "null", "42", "\"lobatto-solution/1\"", "{\"format\":1}", "{\"format\":null}",
      "{\"format\":\"lobatto-solution/1\"}", "{\"format\":\"lobatto-solution/1\",\"phases\":{}}",
      "{\"format\":\"lobatto-solution/1\",\"phases\":7}", "{\"format\":\"lobatto-solution/1\",\"phases\":[null]}",
      "{\"phases\":[{\"mesh\":[]}]}", "{\"phases\":[{\"mesh\":[1e999]}]}", std::string(100000, '['),
      std::string(100000, '[') + std::string(100000, ']')};
  for (const auto& s : cases) read_both(s, excerpt(s));
  // A state row narrower than state_names (read past the row in the warm start).
  json narrow = doc;
  narrow["phases"][0]["states"][1] = json::array({0.0});
  read_both(narrow.dump(), "narrow state row");
  json wide = doc;
  wide["phases"][0]["controls"][0].push_back(1.0);
  read_both(wide.dump(), "wide control row");
}

TEST(FuzzSettings, RandomNamesAndValues) {
  Rng r(20260103);
  const std::vector<std::string> names = {"a", "n", "f", "x", "", "A", "a ", "mesh_grading"};
  for (int c = 0; c < 3000; ++c) {
    Settings s({{"a", "1.5", ""}, {"n", "3", ""}, {"f", "true", ""}, {"x", r.pick(kNasty), ""}});
    try {
      for (size_t k = r.below(4); k > 0; --k) s.set(r.chance(80) ? r.pick(names) : random_bytes(r, 6), random_value(r));
    } catch (const InputError&) {
    }
    const std::string name = r.chance(90) ? r.pick(names) : random_bytes(r, 4);
    try {
      switch (r.below(5)) {
        case 0: {
          const double d = s.number(name);
          EXPECT_TRUE(std::isfinite(d)) << name << "=" << s.text(name);
          break;
        }
        case 1: s.integer(name); break;
        case 2: s.flag(name); break;
        case 3: s.text(name); break;
        default: s.all(); break;
      }
    } catch (const InputError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << "case " << c << ": " << typeid(e).name() << ": " << e.what();
    }
  }
}

TEST(FuzzSettings, IntegerOutOfRangeIsRejected) {
  Settings s({{"n", "3", ""}});
  for (const char* v : {"2147483648", "-2147483649", "4294967297", "9223372036854775807", "99999999999999999999"}) {
    s.set("n", v);
    EXPECT_THROW(s.integer("n"), InputError) << v;
  }
  s.set("n", "2147483647");
  EXPECT_EQ(s.integer("n"), 2147483647);
  s.set("n", "-2147483648");
  EXPECT_EQ(s.integer("n"), -2147483647 - 1);
}

// `solve nope <random options>`: every option is parsed before the (unknown) problem is looked
// up, so the parsers see every value and the answer is always 2, bad input.
int cli(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  Quiet q;
  return run_cli(static_cast<int>(args.size()), argv.data());
}

TEST_F(Fuzz, SolveOptions) {
  const std::string valid = write("cli-valid.json", *valid_);
  const std::string garbage = write("cli-garbage.json", "{\"format\":\"lobatto-solution/1\",\"phases\":[{}]}");
  const std::vector<std::string> flags = {
      "--case", "--set", "--transcription", "--solver", "--segments", "--solver-option", "--scaling",
      "--verify", "--no-verify", "--guess", "--presolve", "--out", "--force", "--quiet", "--plot", "--refine",
      "--refine-passes", "--mesh", "--bogus", "-", "--", "extra"};
  Rng r(20260104);
  for (int c = 0; c < 2000; ++c) {
    std::vector<std::string> args = {"lobatto", "solve", "nope"};
    for (size_t k = 1 + r.below(5); k > 0; --k) {
      args.push_back(r.chance(95) ? r.pick(flags) : random_value(r));
      if (r.chance(85)) {
        const std::string& f = args.back();
        if ((f == "--guess" || f == "--mesh") && r.chance(60)) args.push_back(r.chance(50) ? valid : garbage);
        else args.push_back(random_value(r));
      }
    }
    std::string line;
    for (const auto& a : args) line += " '" + excerpt(a) + "'";
    try {
      EXPECT_EQ(cli(args), 2) << "case " << c << ":" << line;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "case " << c << ": " << typeid(e).name() << ": " << e.what() << "\n" << line;
    }
  }
}

TEST_F(Fuzz, SolveOptionRegressions) {
  for (const std::vector<std::string>& extra : std::vector<std::vector<std::string>>{
           {"--refine-passes", "1e300"}, {"--refine-passes", "-1e300"}, {"--refine-passes", "0.5"},
           {"--refine-passes", "3000000000"}, {"--refine", "1e999"}, {"--segments", "99999999999"},
           {"--segments", ""}, {"--set", "=1"}, {"--guess", "/"}, {"--mesh", "/"}, {"--guess"}, {"--mesh", "."}}) {
    std::vector<std::string> args = {"lobatto", "solve", "nope"};
    args.insert(args.end(), extra.begin(), extra.end());
    EXPECT_EQ(cli(args), 2) << extra[0] << " " << (extra.size() > 1 ? extra[1] : "");
  }
  // --refine-passes takes a whole number: 2.5 used to become 2 passes silently, 0.5 none (and
  // 1e300 was an undefined conversion); now bad input before anything is solved or written.
  const std::string out = (*dir_ / "cli-out").string();
  for (const char* v : {"2.5", "0.5", "1e300"})
    EXPECT_EQ(cli({"lobatto", "solve", "brachistochrone", "--segments", "3", "--no-verify", "--quiet", "--out", out,
                   "--refine-passes", v}),
              2)
        << v;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace lobatto
