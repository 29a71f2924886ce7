// Bounded randomized tests of everything that reads user input: solution.json (read_trajectory,
// read_mesh), problem settings, the `solve` and `sweep` command lines, sweep grids (--grid) and
// sweep result records. Fixed seeds, a few thousand cases,
// a few seconds. Every input must either be accepted or rejected with lobatto::InputError: no
// crash, no hang, no other exception. An input that ever failed stays below as a regression case.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "apps/sweep_grid.h"
#include "apps/sweep_record.h"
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
  const T& pick(const std::vector<T>& v) {
    return v[below(v.size())];
  }
};

std::string random_bytes(Rng& r, size_t max_len) {
  std::string s(r.below(max_len + 1), '\0');
  for (auto& c : s) c = static_cast<char>(r.below(256));
  return s;
}

// Text a parser is likely to trip on: numbers at the edges, separators, nothing at all.
const std::vector<std::string> kNasty = {"",
                                         " ",
                                         "0",
                                         "-0",
                                         "1",
                                         "-1",
                                         "2",
                                         "3",
                                         "10",
                                         "1e308",
                                         "-1e308",
                                         "1e309",
                                         "1e-320",
                                         "nan",
                                         "NaN",
                                         "inf",
                                         "-inf",
                                         "0x10",
                                         "0x1p3",
                                         "2147483647",
                                         "2147483648",
                                         "-2147483649",
                                         "4294967297",
                                         "9223372036854775807",
                                         "9223372036854775808",
                                         "99999999999999999999999",
                                         "1.5",
                                         ".5",
                                         "5.",
                                         "1e",
                                         "e1",
                                         "+",
                                         "-",
                                         "+3",
                                         " 3",
                                         "3 ",
                                         "3\n",
                                         "true",
                                         "false",
                                         "yes",
                                         "on",
                                         "off",
                                         "TRUE",
                                         "a=b",
                                         "=",
                                         "==",
                                         "=b",
                                         "a=",
                                         "a==b",
                                         "1,2",
                                         "1,,2",
                                         ",",
                                         ",1",
                                         "1,",
                                         "3,-1",
                                         "3,0",
                                         "1,2,3,4,5,6,7,8,9",
                                         "0,5",
                                         "1e3",
                                         "abc",
                                         "\t",
                                         std::string(1, '\0'),
                                         std::string("1\0"
                                                     "2",
                                                     3),
                                         std::string(300, '9'),
                                         std::string(5000, 'x'),
                                         "\xff\xfe",
                                         "%s%n",
                                         "../..",
                                         "/",
                                         "."};

std::string random_value(Rng& r) {
  switch (r.below(4)) {
    case 0:
      return random_bytes(r, 12);
    case 1:
      return r.pick(kNasty) + (r.chance(20) ? r.pick(kNasty) : "");
    default:
      return r.pick(kNasty);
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
    case 0:
      return nullptr;
    case 1:
      return r.chance(50);
    case 2:
      return static_cast<int64_t>(r.g());
    case 3:
      return -static_cast<int64_t>(r.below(1000));
    case 4:
      return r.pick(std::vector<double>{0.0, -1.0, 1e308, -1e308, 1e-310, 0.5, 3.0, 1e9});
    case 5:
      return std::numeric_limits<uint64_t>::max();
    case 6:
      return r.pick(kNasty);
    case 7:
      return json::array();
    case 8:
      return json::object();
    case 9: {
      json a = json::array();
      for (size_t i = r.below(4); i > 0; --i) a.push_back(random_json(r, depth + 1));
      return a;
    }
    case 10: {
      json a = json::array();
      for (size_t i = r.below(5); i > 0; --i)
        a.push_back(r.chance(80) ? json(0.25 * static_cast<double>(i)) : random_json(r, depth + 1));
      return a;
    }
    default: {
      json o = json::object();
      for (size_t i = r.below(3); i > 0; --i)
        o[r.pick(std::vector<std::string>{"mesh", "time", "name", "x"})] = random_json(r, depth + 1);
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
      if (parent.is_object())
        parent.erase(p.back());
      else if (parent.is_array())
        parent.erase(std::stoul(p.back()));
      break;
    case 1:
      node = random_json(r);
      break;
    case 2:
      if (node.is_array()) node = json::array();
      break;
    case 3:  // one element more or fewer
      if (node.is_array() && !node.empty()) {
        if (r.chance(50))
          node.erase(node.size() - 1);
        else
          node.push_back(node.back());
      }
      break;
    case 4:  // numbers to the edges
      if (node.is_number())
        node = r.pick(std::vector<double>{-1e308, 1e308, -1.0, 0.0, 1e-300, -0.0});
      else if (node.is_array() && !node.empty())
        node[r.below(node.size())] = random_json(r);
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
        case 0:
          s.resize(r.below(s.size()));
          break;
        case 1:
          s[r.below(s.size())] = static_cast<char>(r.below(256));
          break;
        case 2:
          s[r.below(s.size())] ^= static_cast<char>(1 << r.below(8));
          break;
        case 3:
          s.insert(r.below(s.size()), random_value(r));
          break;
        default:
          s.erase(r.below(s.size()), r.below(40));
          break;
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
  const std::vector<std::string> cases = {"",
                                          "{",
                                          "[]",
                                          "null",
                                          "42",
                                          "\"lobatto-solution/1\"",
                                          "{\"format\":1}",
                                          "{\"format\":null}",
                                          "{\"format\":\"lobatto-solution/1\"}",
                                          "{\"format\":\"lobatto-solution/1\",\"phases\":{}}",
                                          "{\"format\":\"lobatto-solution/1\",\"phases\":7}",
                                          "{\"format\":\"lobatto-solution/1\",\"phases\":[null]}",
                                          "{\"phases\":[{\"mesh\":[]}]}",
                                          "{\"phases\":[{\"mesh\":[1e999]}]}",
                                          std::string(100000, '['),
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
      for (size_t k = r.below(4); k > 0; --k)
        s.set(r.chance(80) ? r.pick(names) : random_bytes(r, 6), random_value(r));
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
        case 1:
          s.integer(name);
          break;
        case 2:
          s.flag(name);
          break;
        case 3:
          s.text(name);
          break;
        default:
          s.all();
          break;
      }
    } catch (const InputError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << "case " << c << ": " << typeid(e).name() << ": " << e.what();
    }
  }
}

TEST(FuzzSettings, IntegerOutOfRangeIsRejected) {
  Settings s({{"n", "3", ""}});
  for (const char* v :
       {"2147483648", "-2147483649", "4294967297", "9223372036854775807", "99999999999999999999"}) {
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
  const std::string garbage =
      write("cli-garbage.json", "{\"format\":\"lobatto-solution/1\",\"phases\":[{}]}");
  const std::vector<std::string> flags = {"--case",
                                          "--set",
                                          "--transcription",
                                          "--solver",
                                          "--segments",
                                          "--solver-option",
                                          "--scaling",
                                          "--verify",
                                          "--no-verify",
                                          "--guess",
                                          "--presolve",
                                          "--out",
                                          "--force",
                                          "--quiet",
                                          "--plot",
                                          "--refine",
                                          "--refine-passes",
                                          "--mesh",
                                          "--bogus",
                                          "-",
                                          "--",
                                          "extra"};
  Rng r(20260104);
  for (int c = 0; c < 2000; ++c) {
    std::vector<std::string> args = {"lobatto", "solve", "nope"};
    for (size_t k = 1 + r.below(5); k > 0; --k) {
      args.push_back(r.chance(95) ? r.pick(flags) : random_value(r));
      if (r.chance(85)) {
        const std::string& f = args.back();
        if ((f == "--guess" || f == "--mesh") && r.chance(60))
          args.push_back(r.chance(50) ? valid : garbage);
        else
          args.push_back(random_value(r));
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
  for (const std::vector<std::string>& extra :
       std::vector<std::vector<std::string>>{{"--refine-passes", "1e300"},
                                             {"--refine-passes", "-1e300"},
                                             {"--refine-passes", "0.5"},
                                             {"--refine-passes", "3000000000"},
                                             {"--refine", "1e999"},
                                             {"--segments", "99999999999"},
                                             {"--segments", ""},
                                             {"--set", "=1"},
                                             {"--guess", "/"},
                                             {"--mesh", "/"},
                                             {"--guess"},
                                             {"--mesh", "."}}) {
    std::vector<std::string> args = {"lobatto", "solve", "nope"};
    args.insert(args.end(), extra.begin(), extra.end());
    EXPECT_EQ(cli(args), 2) << extra[0] << " " << (extra.size() > 1 ? extra[1] : "");
  }
  // --refine-passes takes a whole number: 2.5 used to become 2 passes silently, 0.5 none (and
  // 1e300 was an undefined conversion); now bad input before anything is solved or written.
  const std::string out = (*dir_ / "cli-out").string();
  for (const char* v : {"2.5", "0.5", "1e300"})
    EXPECT_EQ(cli({"lobatto", "solve", "brachistochrone", "--segments", "3", "--no-verify", "--quiet",
                   "--out", out, "--refine-passes", v}),
              2)
        << v;
  EXPECT_FALSE(fs::exists(out));
}

// --grid values: accepted (with a product that matches the points, unique file-name-safe ids)
// or an InputError.
std::string random_grid_spec(Rng& r) {
  const std::vector<std::string> keys = {"g", "isp", "final_radius", "a.b", "x-y", "", "=", "k k", "ü"};
  std::string spec = r.chance(90) ? r.pick(keys) : random_bytes(r, 4);
  if (r.chance(95)) spec += "=";
  const bool range = r.chance(40);
  const size_t n = r.below(4) + (range ? 2 : 0);
  for (size_t k = 0; k <= n; ++k) {
    if (k > 0) spec += range && r.chance(90) ? ":" : ",";
    spec += r.chance(15) ? std::to_string(r.below(12000)) : random_value(r);
  }
  return spec;
}

TEST(FuzzSweepGrid, RandomSpecs) {
  Rng r(20261213);
  int accepted = 0;
  for (int c = 0; c < 4000; ++c) {
    std::vector<std::string> specs;
    for (size_t k = r.below(4); k > 0; --k) specs.push_back(random_grid_spec(r));
    if (r.chance(5) && !specs.empty()) specs.push_back(specs.front());  // a repeated key
    std::string line;
    for (const auto& s : specs) line += " --grid '" + excerpt(s) + "'";
    try {
      const std::vector<GridAxis> axes = parse_grid(specs);
      ++accepted;
      size_t product = 1;
      std::set<std::string> keys;
      for (const auto& a : axes) {
        product *= a.values.size();
        EXPECT_TRUE(keys.insert(a.key).second) << line;
        EXPECT_FALSE(a.values.empty()) << line;
        for (const auto& v : a.values) EXPECT_FALSE(v.empty()) << line;
      }
      EXPECT_LE(product, kMaxGridPoints) << line;
      if (product > 2000) continue;  // enumerating is the same code, only slower
      const std::vector<GridPoint> points = grid_points(axes);
      ASSERT_EQ(points.size(), product) << line;
      std::set<std::string> ids;
      for (const auto& p : points) {
        EXPECT_TRUE(ids.insert(p.id).second) << "duplicate id " << p.id << " from" << line;
        EXPECT_FALSE(p.id.empty()) << line;
        EXPECT_LE(p.id.size(), 200u) << line;
        EXPECT_EQ(p.id.find_first_of(std::string("/\0", 2)), std::string::npos) << p.id;
      }
    } catch (const InputError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << "case " << c << ": " << typeid(e).name() << ": " << e.what() << "\n" << line;
    }
  }
  EXPECT_GT(accepted, 100);  // the generator reaches the accepting paths too
}

TEST(FuzzSweepGrid, Regressions) {
  for (const char* spec :
       {"g=1:2:0", "g=1:2:-1", "g=1:2:10001", "g=1:2:1e3", "g=1:2", "g=1:2:3:4", "g=nan:1:3", "g=1:inf:3",
        "g=1:1:2", "g=", "g=,", "g=1,,2", "=1", "g", "k k=1", "g=1,1"})
    EXPECT_THROW(parse_grid({spec}), InputError) << spec;
  EXPECT_THROW(parse_grid({}), InputError);
  EXPECT_THROW(parse_grid({"g=1", "g=2"}), InputError);
  EXPECT_THROW(parse_grid({"a=0:1:10000", "b=0:1:11"}), InputError);  // more than kMaxGridPoints
  const auto axes = parse_grid({"isp=4000:6000:3", "final_radius=2,3"});
  const auto points = grid_points(axes);
  ASSERT_EQ(points.size(), 6u);
  EXPECT_EQ(points[0].id, "isp=4000,final_radius=2");
  EXPECT_EQ(points[1].id, "isp=4000,final_radius=3");
  EXPECT_EQ(points[2].id, "isp=5000,final_radius=2");
  EXPECT_EQ(parse_grid({"x=0:1:5"})[0].values, (std::vector<std::string>{"0", "0.25", "0.5", "0.75", "1"}));
  // Characters a file name should not carry are replaced, and a hash keeps the ids apart.
  const std::string a = point_id({{"x", "a/b"}}), b = point_id({{"x", "a_b"}});
  EXPECT_NE(a, b);
  EXPECT_EQ(b, "x=a_b");
  EXPECT_EQ(a.find('/'), std::string::npos);
  // Nearest converged neighbour in grid-index space; ties to the earlier point.
  const auto n = nearest_point(points, 5, [](size_t i) { return i == 0 || i == 3 || i == 4; });
  ASSERT_TRUE(n);
  EXPECT_EQ(*n, 3u);
  EXPECT_FALSE(nearest_point(points, 0, [](size_t i) { return i == 0; }));
}

// Result records are read back from disk after crashes: anything is parsed or refused, never thrown.
TEST(FuzzSweepRecord, TruncatedAndMutated) {
  PointRecord rec;
  rec.id = "isp=5000,final_radius=2";
  rec.settings = {{"isp", "5000"}, {"final_radius", "2"}};
  rec.status = "optimal";
  rec.start = "neighbour:isp=4000,final_radius=2";
  rec.objective = 33.75;
  rec.iterations = 12;
  rec.wall_seconds = 0.5;
  rec.summary = {{"tof_days", 33.75}, {"mass_ratio", 0.94}};
  rec.message = "Ipopt: SUCCESS";
  const std::string text = record_json(rec).dump(1);
  const auto back = parse_record(text);
  ASSERT_TRUE(back);
  EXPECT_EQ(record_json(*back), record_json(rec));
  for (size_t n = 0; n < text.size(); ++n)
    EXPECT_FALSE(parse_record(text.substr(0, n))) << n;  // every truncation
  Rng r(20261214);
  for (int c = 0; c < 3000; ++c) {
    std::string t = text;
    for (size_t k = 1 + r.below(4); k > 0; --k) {
      const size_t at = r.below(t.size());
      switch (r.below(3)) {
        case 0:
          t[at] = static_cast<char>(r.below(256));
          break;
        case 1:
          t.erase(at, 1 + r.below(8));
          break;
        default:
          t.insert(at, r.pick(kNasty));
          break;
      }
    }
    try {
      parse_record(t);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "case " << c << ": " << typeid(e).name() << ": " << e.what();
    }
  }
}

// `sweep nope <random options>`: like `solve`, every value is parsed before the problem is
// looked up, so the answer is always 2 and nothing is solved.
TEST_F(Fuzz, SweepOptions) {
  const std::vector<std::string> flags = {
      "--grid",     "--case",      "--set", "--transcription", "--solver", "--segments", "--solver-option",
      "--presolve", "--no-verify", "--out", "--jobs",          "--bogus",  "-",          "--",
      "extra"};
  Rng r(20261215);
  for (int c = 0; c < 1500; ++c) {
    std::vector<std::string> args = {"lobatto", "sweep", "nope"};
    for (size_t k = 1 + r.below(5); k > 0; --k) {
      args.push_back(r.chance(95) ? r.pick(flags) : random_value(r));
      if (r.chance(85))
        args.push_back(args.back() == "--grid" && r.chance(60) ? random_grid_spec(r) : random_value(r));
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

}  // namespace
}  // namespace lobatto
