#include "framework/problem_file.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include "framework/errors.h"
#include "framework/expression_tape.h"

namespace lobatto {

namespace {

using json = nlohmann::json;

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw InputError(path + ": " + what);
}

std::string kind_of(const json& j) {
  if (j.is_null()) return "null";
  if (j.is_boolean()) return "a boolean";
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_array()) return "an array";
  return "an object";
}

const json& member(const json& o, const std::string& key, const std::string& path) {
  if (!o.is_object()) fail(path, "must be an object, got " + kind_of(o));
  auto it = o.find(key);
  if (it == o.end()) fail(path, "has no '" + key + "' (it is required)");
  return *it;
}
bool present(const json& o, const std::string& key) {
  return o.is_object() && o.contains(key) && !o[key].is_null();
}

std::string text(const json& j, const std::string& path) {
  if (!j.is_string()) fail(path, "must be a string, got " + kind_of(j));
  return j.get<std::string>();
}
std::string text_or(const json& o, const std::string& key, const std::string& path,
                    const std::string& otherwise) {
  return present(o, key) ? text(o[key], path + "." + key) : otherwise;
}
double real(const json& j, const std::string& path) {
  if (!j.is_number()) fail(path, "must be a number, got " + kind_of(j));
  return j.get<double>();
}
int integer(const json& j, const std::string& path) {
  if (!j.is_number_integer()) fail(path, "must be an integer, got " + kind_of(j));
  const auto v = j.get<long long>();
  if (v < 0 || v > 1000000000) fail(path, "is out of range: " + std::to_string(v));
  return static_cast<int>(v);
}
const json& array(const json& j, const std::string& path) {
  if (!j.is_array()) fail(path, "must be an array, got " + kind_of(j));
  return j;
}
std::string at(const std::string& path, size_t k) { return path + "[" + std::to_string(k) + "]"; }

// ----- graphs -----

struct Leaf {
  enum Kind { constant, setting, state, control, time, parameter, x0, t0, xf, tf, u0, uf } kind = constant;
  int index = -1, phase = -1;
  double value = 0;
  std::string name;  // a setting's
};

struct GraphNode {
  bool leaf = false;
  Leaf l;
  TapeOp op = TapeOp::add;
  int arity = 0;
  int args[3] = {-1, -1, -1};
};

struct Graph {
  std::vector<GraphNode> nodes;
  std::vector<int> outputs;
};
using GraphPtr = std::shared_ptr<const Graph>;

// What a function may read. Phase sizes are known when the file is read, so positions are fixed.
struct Context {
  enum Kind { numbers, point, initial, final, both, link, objective } kind = numbers;
  int phase = -1, from = -1, to = -1;
  std::string what;  // "phase 'descent' dynamics", for messages
};

struct Sizes {
  std::vector<int> nx, nu;
  std::vector<std::string> phases;
  int np = 0;
  std::set<std::string> settings;
};

const char* may_read(Context::Kind k) {
  switch (k) {
    case Context::numbers:
      return "constants and settings";
    case Context::point:
      return "x, u, t, p (and constants, settings)";
    case Context::initial:
      return "x0 and t0 of its phase, p (and constants, settings)";
    case Context::final:
      return "xf and tf of its phase, p (and constants, settings)";
    case Context::both:
      return "x0, t0, xf, tf of its phase, p (and constants, settings)";
    case Context::link:
      return "xf and tf of the 'from' phase, x0 and t0 of the 'to' phase, p (and constants, settings)";
    case Context::objective:
      return "x0, t0, xf, tf, u0, uf of any phase, p (and constants, settings)";
  }
  return "";
}

Leaf parse_leaf(const json& n, const std::string& path, const Context& c, const Sizes& s) {
  const std::string op = n[0].get<std::string>();
  Leaf l;
  auto refuse = [&](const std::string& why) {
    fail(path, n.dump() + " " + why + "; " + c.what + " may read " + may_read(c.kind));
  };
  auto index_arg = [&](size_t k) {
    if (n.size() <= k) fail(path, "'" + op + "' needs an index as argument " + std::to_string(k));
    return integer(n[k], path + "[" + std::to_string(k) + "]");
  };
  auto phase_arg = [&](size_t k, int own) -> int {
    if (n.size() <= k) {
      if (own < 0) fail(path, "'" + op + "' needs a phase index as argument " + std::to_string(k));
      return own;
    }
    const int p = integer(n[k], path + "[" + std::to_string(k) + "]");
    if (p >= static_cast<int>(s.phases.size()))
      fail(path, "phase index " + std::to_string(p) + " is out of range (" + std::to_string(s.phases.size()) +
                     " phases)");
    return p;
  };
  if (op == "c") {
    l.kind = Leaf::constant;
    if (n.size() != 2) fail(path, "a constant is [\"c\", value]");
    l.value = real(n[1], path + "[1]");
    return l;
  }
  if (op == "s") {
    l.kind = Leaf::setting;
    if (n.size() != 2) fail(path, "a setting is [\"s\", name]");
    l.name = text(n[1], path + "[1]");
    if (!s.settings.count(l.name)) {
      std::string valid;
      for (const auto& v : s.settings) valid += (valid.empty() ? "" : ", ") + v;
      fail(path, "unknown setting '" + l.name + "'; declared: " + (valid.empty() ? "none" : valid));
    }
    return l;
  }
  if (c.kind == Context::numbers) refuse("is not a constant");
  if (op == "p") {
    l.kind = Leaf::parameter;
    l.index = index_arg(1);
    if (l.index >= s.np)
      fail(path, "parameter " + std::to_string(l.index) + " is out of range (" + std::to_string(s.np) +
                     " parameters)");
    return l;
  }
  const bool point = op == "x" || op == "u" || op == "t";
  const bool start = op == "x0" || op == "t0", end = op == "xf" || op == "tf";
  if (op == "u0" || op == "uf") {  // a control at a phase's end: objectives only
    if (c.kind != Context::objective) refuse("reads an end's control, which only the objective may");
    l.kind = op == "u0" ? Leaf::u0 : Leaf::uf;
    l.index = index_arg(1);
    l.phase = phase_arg(2, -1);
    if (l.index >= s.nu[l.phase])
      fail(path, "control " + std::to_string(l.index) + " is out of range (phase '" + s.phases[l.phase] +
                     "' has " + std::to_string(s.nu[l.phase]) + ")");
    if (n.size() > 3) fail(path, "too many arguments for '" + op + "'");
    return l;
  }
  if (!point && !start && !end) fail(path, "unknown operation '" + op + "'");
  if (point) {
    if (c.kind != Context::point) refuse("reads a point's value");
    l.phase = c.phase;
    if (op == "t") {
      l.kind = Leaf::time;
      if (n.size() != 1) fail(path, "time is [\"t\"]");
      return l;
    }
    l.kind = op == "x" ? Leaf::state : Leaf::control;
    l.index = index_arg(1);
    const int size = op == "x" ? s.nx[c.phase] : s.nu[c.phase];
    if (l.index >= size)
      fail(path, std::string(op == "x" ? "state " : "control ") + std::to_string(l.index) +
                     " is out of range (phase '" + s.phases[c.phase] + "' has " + std::to_string(size) + ")");
    return l;
  }
  const bool is_time = op == "t0" || op == "tf";
  const size_t phase_pos = is_time ? 1 : 2;
  const int own =
      (c.kind == Context::initial || c.kind == Context::final || c.kind == Context::both) ? c.phase : -1;
  l.phase = phase_arg(phase_pos, own);
  l.kind = op == "x0" ? Leaf::x0 : op == "t0" ? Leaf::t0 : op == "xf" ? Leaf::xf : Leaf::tf;
  if (!is_time) {
    l.index = index_arg(1);
    if (l.index >= s.nx[l.phase])
      fail(path, "state " + std::to_string(l.index) + " is out of range (phase '" + s.phases[l.phase] +
                     "' has " + std::to_string(s.nx[l.phase]) + ")");
  }
  if (n.size() > phase_pos + 1) fail(path, "too many arguments for '" + op + "'");
  switch (c.kind) {
    case Context::point:
      refuse("reads an endpoint value");
      break;
    case Context::initial:
      if (!start || l.phase != c.phase) refuse("is not of its phase's initial point");
      break;
    case Context::final:
      if (!end || l.phase != c.phase) refuse("is not of its phase's final point");
      break;
    case Context::both:
      if (l.phase != c.phase) refuse("is of another phase");
      break;
    case Context::link:
      if ((end && l.phase != c.from) || (start && l.phase != c.to)) refuse("is not an end the link joins");
      break;
    default:
      break;
  }
  return l;
}

// outputs: the number the function must have, or -1 for any (at least one).
GraphPtr parse_graph(const json& g, const std::string& path, const Context& c, const Sizes& s, int outputs) {
  auto r = std::make_shared<Graph>();
  const json& nodes = array(member(g, "nodes", path), path + ".nodes");
  for (size_t k = 0; k < nodes.size(); ++k) {
    const std::string np = at(path + ".nodes", k);
    const json& n = nodes[k];
    if (!n.is_array() || n.empty() || !n[0].is_string())
      fail(np, "a node is an array [operation, arguments...], got " + n.dump());
    GraphNode node;
    const std::string op = n[0].get<std::string>();
    if (tape_op_from_name(op, node.op, node.arity)) {
      if (static_cast<int>(n.size()) != node.arity + 1)
        fail(np, "'" + op + "' takes " + std::to_string(node.arity) + " argument" +
                     (node.arity == 1 ? "" : "s") + ", got " + std::to_string(n.size() - 1));
      for (int a = 0; a < node.arity; ++a) {
        const int arg = integer(n[a + 1], np + "[" + std::to_string(a + 1) + "]");
        if (arg >= static_cast<int>(k))
          fail(np,
               "argument " + std::to_string(arg) + " is not an earlier node (nodes are in evaluation order)");
        node.args[a] = arg;
      }
    } else {
      node.leaf = true;
      node.l = parse_leaf(n, np, c, s);
    }
    r->nodes.push_back(node);
  }
  const json& outs = array(member(g, "outputs", path), path + ".outputs");
  if (outs.empty()) fail(path + ".outputs", "a function needs at least one output");
  if (outputs >= 0 && static_cast<int>(outs.size()) != outputs)
    fail(path + ".outputs", c.what + " must have " + std::to_string(outputs) + " output" +
                                (outputs == 1 ? "" : "s") + ", got " + std::to_string(outs.size()));
  for (size_t k = 0; k < outs.size(); ++k) {
    const int o = integer(outs[k], at(path + ".outputs", k));
    if (o >= static_cast<int>(r->nodes.size()))
      fail(at(path + ".outputs", k),
           "node " + std::to_string(o) + " does not exist (" + std::to_string(r->nodes.size()) + " nodes)");
    r->outputs.push_back(o);
  }
  return r;
}

// The graph as a tape: settings become constants, every other leaf the input `position` gives it.
template <class Position>
std::shared_ptr<ExpressionTape> build_tape(const Graph& g, int inputs, const Position& position,
                                           const Settings& s) {
  auto tape = std::make_shared<ExpressionTape>(inputs);
  std::vector<int> id(g.nodes.size());
  for (size_t k = 0; k < g.nodes.size(); ++k) {
    const GraphNode& n = g.nodes[k];
    if (n.leaf) {
      if (n.l.kind == Leaf::constant)
        id[k] = tape->constant(n.l.value);
      else if (n.l.kind == Leaf::setting)
        id[k] = tape->constant(s.number(n.l.name));
      else
        id[k] = tape->input(position(n.l));
    } else if (n.arity == 1) {
      id[k] = tape->unary(n.op, id[n.args[0]]);
    } else if (n.arity == 2) {
      id[k] = tape->binary(n.op, id[n.args[0]], id[n.args[1]]);
    } else {
      id[k] = tape->if_else(id[n.args[0]], id[n.args[1]], id[n.args[2]]);
    }
  }
  std::vector<int> outs;
  for (int o : g.outputs) outs.push_back(id[o]);
  tape->finish(std::move(outs));
  return tape;
}

// ----- numbers that may depend on settings -----

struct Num {
  bool null = false;
  double value = 0;
  GraphPtr graph;
  double get(const Settings& s, double if_null) const {
    if (null) return if_null;
    if (!graph) return value;
    return build_tape(
               *graph, 0, [](const Leaf&) { return 0; }, s)
        ->constant_output(0);
  }
};

Num parse_num(const json& j, const std::string& path, const Sizes& s) {
  Num n;
  if (j.is_null())
    n.null = true;
  else if (j.is_number())
    n.value = j.get<double>();
  else if (j.is_object())
    n.graph = parse_graph(j, path, {Context::numbers, -1, -1, -1, path}, s, 1);
  else
    fail(path, "must be a number, null or a graph of constants and settings, got " + kind_of(j));
  return n;
}
Num num_or_null(const json& o, const std::string& key, const std::string& path, const Sizes& s) {
  if (!o.is_object()) fail(path, "must be an object, got " + kind_of(o));
  return o.contains(key) ? parse_num(o[key], path + "." + key, s) : Num{true, 0, nullptr};
}
std::vector<Num> nums(const json& j, const std::string& path, const Sizes& s, int size) {
  array(j, path);
  if (size >= 0 && static_cast<int>(j.size()) != size)
    fail(path, "must have " + std::to_string(size) + " entries, got " + std::to_string(j.size()));
  std::vector<Num> r;
  for (size_t k = 0; k < j.size(); ++k) r.push_back(parse_num(j[k], at(path, k), s));
  return r;
}

// ----- the problem -----

struct VarF {
  std::string name;
  Num lower, upper, scale, period;
  std::string unit;
};
struct PieceF {
  std::string name;
  GraphPtr fn;
  Num lower, upper;
  Phase::Ends ends = Phase::Ends::both;
};
struct GuessF {
  std::vector<Num> time;
  std::vector<std::vector<Num>> states, controls;
};
struct PhaseF {
  std::string name;
  std::vector<VarF> states, controls;
  std::optional<std::array<Num, 3>> t0, tf;
  std::vector<Num> x0l, x0u, xfl, xfu;
  GraphPtr dynamics, integrand;
  std::vector<PieceF> path, boundary, integrals, end_points;
  struct SmoothnessF {
    std::string control;
    bool rate = false;  // rate bounds given
    Num rate_lower, rate_upper;
    bool continuous = false, rate_continuous = false;
  };
  std::vector<SmoothnessF> smoothness;
  struct ControlEndF {
    std::string control;
    bool final = false;
    Num lower, upper;
  };
  std::vector<ControlEndF> control_ends;
  int segments = 0;
  std::vector<double> mesh;
  std::vector<int> degrees;  // radau: one for every segment, or one per segment
  std::optional<GuessF> guess;
  std::optional<Num> time_period;
  std::string time_unit;
};
struct LinkF {
  std::string name;
  int from, to;
  GraphPtr fn;
  std::vector<Num> lower, upper;
};
struct ParamF {
  std::string name;
  Num lower, upper, guess, scale;
};
struct CheckF {
  Num value;
  Num lower, upper;
  std::string message;
};
struct FileProblem {
  std::vector<CheckF> checks;
  std::vector<PhaseF> phases;
  std::vector<ParamF> parameters;
  std::vector<LinkF> links;
  struct ContinuityF {
    int from = 0, to = 0;
    std::optional<std::vector<std::string>> states;  // none: every state the phases share
  };
  std::vector<ContinuityF> continuity;
  struct ControlLinkF {
    int from = 0, to = 0;
    std::vector<std::string> controls;  // none: every control the phases share
  };
  std::vector<ControlLinkF> control_links;
  bool maximize = false;
  GraphPtr mayer;
  std::string objective_description;
  std::optional<Num> published;
  std::string published_source;
  Sizes sizes;
};

std::vector<VarF> parse_vars(const json& j, const std::string& path, const Sizes& s) {
  std::vector<VarF> r;
  std::set<std::string> seen;
  for (size_t k = 0; k < array(j, path).size(); ++k) {
    const std::string p = at(path, k);
    VarF v;
    v.name = text(member(j[k], "name", p), p + ".name");
    if (v.name.empty()) fail(p + ".name", "must not be empty");
    if (!seen.insert(v.name).second) fail(p + ".name", "'" + v.name + "' is declared twice");
    v.lower = num_or_null(j[k], "lower", p, s);
    v.upper = num_or_null(j[k], "upper", p, s);
    v.scale = num_or_null(j[k], "scale", p, s);
    v.period = num_or_null(j[k], "period", p, s);
    if (present(j[k], "unit")) v.unit = text(j[k]["unit"], p + ".unit");
    r.push_back(std::move(v));
  }
  return r;
}

int phase_by_name(const json& j, const std::string& path, const Sizes& s) {
  const std::string n = text(j, path);
  for (size_t i = 0; i < s.phases.size(); ++i)
    if (s.phases[i] == n) return static_cast<int>(i);
  std::string valid;
  for (const auto& p : s.phases) valid += (valid.empty() ? "" : ", ") + p;
  fail(path, "unknown phase '" + n + "'; phases: " + valid);
}

std::array<Num, 3> parse_time(const json& j, const std::string& path, const Sizes& s) {
  return {num_or_null(j, "lower", path, s), num_or_null(j, "upper", path, s),
          num_or_null(j, "guess", path, s)};
}

void parse_phase_functions(const json& j, const std::string& path, int i, FileProblem& f) {
  PhaseF& ph = f.phases[i];
  const Sizes& s = f.sizes;
  const std::string who = "phase '" + ph.name + "'";
  ph.dynamics = parse_graph(member(j, "dynamics", path), path + ".dynamics",
                            {Context::point, i, -1, -1, who + " dynamics"}, s, s.nx[i]);
  if (present(j, "integral_cost"))
    ph.integrand = parse_graph(j["integral_cost"], path + ".integral_cost",
                               {Context::point, i, -1, -1, who + " integral cost"}, s, 1);
  if (present(j, "path")) {
    const json& a = array(j["path"], path + ".path");
    for (size_t k = 0; k < a.size(); ++k) {
      const std::string p = at(path + ".path", k);
      PieceF c;
      c.name = text(member(a[k], "name", p), p + ".name");
      c.fn = parse_graph(member(a[k], "function", p), p + ".function",
                         {Context::point, i, -1, -1, who + " path constraint '" + c.name + "'"}, s, 1);
      c.lower = num_or_null(a[k], "lower", p, s);
      c.upper = num_or_null(a[k], "upper", p, s);
      ph.path.push_back(std::move(c));
    }
  }
  for (const char* key : {"integral_constraints", "end_points"}) {
    if (!present(j, key)) continue;
    const bool integral = std::string(key) == "integral_constraints";
    const json& a = array(j[key], path + "." + key);
    for (size_t k = 0; k < a.size(); ++k) {
      const std::string p = at(path + "." + key, k);
      PieceF c;
      c.name = text(member(a[k], "name", p), p + ".name");
      if (!integral) {
        const std::string ends = text(member(a[k], "ends", p), p + ".ends");
        if (ends != "initial" && ends != "final")
          fail(p + ".ends", "must be initial or final, got '" + ends + "'");
        c.ends = ends == "initial" ? Phase::Ends::initial : Phase::Ends::final;
      }
      c.fn = parse_graph(
          member(a[k], "function", p), p + ".function",
          {Context::point, i, -1, -1,
           who + (integral ? " integral constraint '" : " end-point constraint '") + c.name + "'"},
          s, 1);
      c.lower = num_or_null(a[k], "lower", p, s);
      c.upper = num_or_null(a[k], "upper", p, s);
      (integral ? ph.integrals : ph.end_points).push_back(std::move(c));
    }
  }
  if (present(j, "control_ends")) {
    const json& a = array(j["control_ends"], path + ".control_ends");
    for (size_t k = 0; k < a.size(); ++k) {
      const std::string p = at(path + ".control_ends", k);
      PhaseF::ControlEndF c;
      c.control = text(member(a[k], "control", p), p + ".control");
      const std::string ends = text(member(a[k], "ends", p), p + ".ends");
      if (ends != "initial" && ends != "final")
        fail(p + ".ends", "must be initial or final, got '" + ends + "'");
      c.final = ends == "final";
      c.lower = num_or_null(a[k], "lower", p, s);
      c.upper = num_or_null(a[k], "upper", p, s);
      ph.control_ends.push_back(std::move(c));
    }
  }
  if (present(j, "control_smoothness")) {
    const json& a = array(j["control_smoothness"], path + ".control_smoothness");
    for (size_t k = 0; k < a.size(); ++k) {
      const std::string p = at(path + ".control_smoothness", k);
      PhaseF::SmoothnessF c;
      c.control = text(member(a[k], "control", p), p + ".control");
      const auto flag = [&](const char* name) {
        if (!present(a[k], name)) return false;
        if (!a[k][name].is_boolean())
          fail(p + "." + name, "must be true or false, got " + kind_of(a[k][name]));
        return a[k][name].get<bool>();
      };
      c.rate = present(a[k], "rate_lower") || present(a[k], "rate_upper");
      c.rate_lower = num_or_null(a[k], "rate_lower", p, s);
      c.rate_upper = num_or_null(a[k], "rate_upper", p, s);
      c.continuous = flag("continuous");
      c.rate_continuous = flag("rate_continuous");
      ph.smoothness.push_back(std::move(c));
    }
  }
  if (present(j, "boundary")) {
    const json& a = array(j["boundary"], path + ".boundary");
    for (size_t k = 0; k < a.size(); ++k) {
      const std::string p = at(path + ".boundary", k);
      PieceF c;
      c.name = text(member(a[k], "name", p), p + ".name");
      const std::string ends = text(member(a[k], "ends", p), p + ".ends");
      Context ctx{Context::both, i, -1, -1, who + " boundary function '" + c.name + "'"};
      if (ends == "initial") {
        c.ends = Phase::Ends::initial;
        ctx.kind = Context::initial;
      } else if (ends == "final") {
        c.ends = Phase::Ends::final;
        ctx.kind = Context::final;
      } else if (ends != "both") {
        fail(p + ".ends", "must be initial, final or both, got '" + ends + "'");
      }
      c.fn = parse_graph(member(a[k], "function", p), p + ".function", ctx, s, 1);
      c.lower = num_or_null(a[k], "lower", p, s);
      c.upper = num_or_null(a[k], "upper", p, s);
      ph.boundary.push_back(std::move(c));
    }
  }
}

GuessF parse_guess(const json& j, const std::string& path, const Sizes& s, int nx, int nu) {
  GuessF g;
  g.time = nums(member(j, "time", path), path + ".time", s, -1);
  const json& xs = array(member(j, "states", path), path + ".states");
  const json no_controls = json::array();
  json empty_rows = json::array();
  if (nu == 0 && !present(j, "controls"))
    for (size_t k = 0; k < g.time.size(); ++k) empty_rows.push_back(no_controls);
  const json& us = nu == 0 && !present(j, "controls")
                       ? empty_rows
                       : array(member(j, "controls", path), path + ".controls");
  if (xs.size() != g.time.size() || us.size() != g.time.size())
    fail(path, "time, states and controls must have one entry per point (" + std::to_string(g.time.size()) +
                   " times, " + std::to_string(xs.size()) + " states, " + std::to_string(us.size()) +
                   " controls)");
  for (size_t k = 0; k < xs.size(); ++k) g.states.push_back(nums(xs[k], at(path + ".states", k), s, nx));
  for (size_t k = 0; k < us.size(); ++k) g.controls.push_back(nums(us[k], at(path + ".controls", k), s, nu));
  return g;
}

FileProblem parse_problem(const json& doc, ProblemInfo& info) {
  FileProblem f;
  Sizes& s = f.sizes;
  info.name = text(member(doc, "name", "document"), "name");
  if (info.name.empty()) fail("name", "must not be empty");
  info.description = text_or(doc, "description", "document", "");
  if (present(doc, "settings")) {
    const json& a = array(doc["settings"], "settings");
    for (size_t k = 0; k < a.size(); ++k) {
      const std::string p = at("settings", k);
      SettingSpec spec{text(member(a[k], "name", p), p + ".name"),
                       text(member(a[k], "default", p), p + ".default"), text_or(a[k], "description", p, "")};
      if (!s.settings.insert(spec.name).second) fail(p + ".name", "'" + spec.name + "' is declared twice");
      info.settings.push_back(spec);
    }
  }
  if (present(doc, "cases")) {
    const json& a = array(doc["cases"], "cases");
    for (size_t k = 0; k < a.size(); ++k) {
      const std::string p = at("cases", k);
      ProblemCase c;
      c.name = text(member(a[k], "name", p), p + ".name");
      c.description = text_or(a[k], "description", p, "");
      if (present(a[k], "settings")) {
        if (!a[k]["settings"].is_object()) fail(p + ".settings", "must be an object of setting names");
        for (const auto& [key, v] : a[k]["settings"].items()) {
          if (!s.settings.count(key)) fail(p + ".settings", "unknown setting '" + key + "'");
          c.settings[key] = text(v, p + ".settings." + key);
        }
      }
      if (present(a[k], "reference")) {
        if (!a[k]["reference"].is_object()) fail(p + ".reference", "must be an object of numbers");
        for (const auto& [key, v] : a[k]["reference"].items())
          c.reference[key] = real(v, p + ".reference." + key);
      }
      c.reference_source = text_or(a[k], "reference_source", p, "");
      info.cases.push_back(std::move(c));
    }
  }
  info.default_transcription = text_or(doc, "default_transcription", "document", "hermite-simpson");
  if (present(doc, "default_segments")) {
    if (!doc["default_segments"].is_object()) fail("default_segments", "must be an object");
    for (const auto& [key, v] : doc["default_segments"].items()) {
      std::vector<int> n;
      for (size_t k = 0; k < array(v, "default_segments." + key).size(); ++k) {
        n.push_back(integer(v[k], at("default_segments." + key, k)));
        if (n.back() < 1) fail(at("default_segments." + key, k), "must be at least 1");
      }
      info.default_segments[key] = n;
    }
  }

  if (present(doc, "checks")) {
    const json& a = array(doc["checks"], "checks");
    for (size_t k = 0; k < a.size(); ++k) {
      const std::string p = at("checks", k);
      CheckF c;
      c.message = text(member(a[k], "message", p), p + ".message");
      c.value = parse_num(member(a[k], "value", p), p + ".value", s);
      c.lower = num_or_null(a[k], "lower", p, s);
      c.upper = num_or_null(a[k], "upper", p, s);
      f.checks.push_back(std::move(c));
    }
  }

  // Sizes first: every graph is checked against them.
  const json& phases = array(member(doc, "phases", "document"), "phases");
  if (phases.empty()) fail("phases", "a problem needs at least one phase");
  std::set<std::string> names;
  for (size_t i = 0; i < phases.size(); ++i) {
    const std::string p = at("phases", i);
    PhaseF ph;
    ph.name = text(member(phases[i], "name", p), p + ".name");
    if (ph.name.empty()) fail(p + ".name", "must not be empty");
    if (!names.insert(ph.name).second) fail(p + ".name", "phase '" + ph.name + "' is declared twice");
    ph.states = parse_vars(member(phases[i], "states", p), p + ".states", s);
    if (ph.states.empty()) fail(p + ".states", "a phase needs at least one state");
    ph.controls = present(phases[i], "controls") ? parse_vars(phases[i]["controls"], p + ".controls", s)
                                                 : std::vector<VarF>{};
    s.phases.push_back(ph.name);
    s.nx.push_back(static_cast<int>(ph.states.size()));
    s.nu.push_back(static_cast<int>(ph.controls.size()));
    f.phases.push_back(std::move(ph));
  }
  if (present(doc, "parameters")) {
    const json& a = array(doc["parameters"], "parameters");
    for (size_t k = 0; k < a.size(); ++k) {
      const std::string p = at("parameters", k);
      ParamF q{text(member(a[k], "name", p), p + ".name"), num_or_null(a[k], "lower", p, s),
               num_or_null(a[k], "upper", p, s), num_or_null(a[k], "guess", p, s),
               num_or_null(a[k], "scale", p, s)};
      f.parameters.push_back(std::move(q));
    }
  }
  s.np = static_cast<int>(f.parameters.size());

  for (size_t i = 0; i < phases.size(); ++i) {
    const std::string p = at("phases", i);
    const json& j = phases[i];
    PhaseF& ph = f.phases[i];
    const int nx = s.nx[i];
    if (present(j, "initial_time")) ph.t0 = parse_time(j["initial_time"], p + ".initial_time", s);
    ph.tf = parse_time(member(j, "final_time", p), p + ".final_time", s);
    auto ends = [&](const char* key, std::vector<Num>& lo, std::vector<Num>& up) {
      lo.assign(nx, Num{true, 0, nullptr});
      up.assign(nx, Num{true, 0, nullptr});
      if (!present(j, key)) return;
      const std::string q = p + "." + key;
      if (present(j[key], "lower")) lo = nums(j[key]["lower"], q + ".lower", s, nx);
      if (present(j[key], "upper")) up = nums(j[key]["upper"], q + ".upper", s, nx);
    };
    ends("initial", ph.x0l, ph.x0u);
    ends("final", ph.xfl, ph.xfu);
    parse_phase_functions(j, p, static_cast<int>(i), f);
    if (present(j, "mesh")) {
      for (size_t k = 0; k < array(j["mesh"], p + ".mesh").size(); ++k)
        ph.mesh.push_back(real(j["mesh"][k], at(p + ".mesh", k)));
      if (ph.mesh.empty()) fail(p + ".mesh", "must have at least one segment");
    } else if (present(j, "segments")) {
      ph.segments = integer(j["segments"], p + ".segments");
      if (ph.segments < 1) fail(p + ".segments", "must be at least 1");
    }
    if (present(j, "degrees")) {
      if (j["degrees"].is_array()) {
        for (size_t k = 0; k < j["degrees"].size(); ++k)
          ph.degrees.push_back(integer(j["degrees"][k], at(p + ".degrees", k)));
        if (ph.degrees.empty()) fail(p + ".degrees", "must have at least one degree");
      } else {
        ph.degrees.push_back(integer(j["degrees"], p + ".degrees"));
      }
      for (size_t k = 0; k < ph.degrees.size(); ++k)
        if (ph.degrees[k] < 1) fail(at(p + ".degrees", k), "a degree must be at least 1");
    }
    if (present(j, "guess")) ph.guess = parse_guess(j["guess"], p + ".guess", s, nx, s.nu[i]);
    if (present(j, "time_period")) ph.time_period = parse_num(j["time_period"], p + ".time_period", s);
    if (present(j, "time_unit")) ph.time_unit = text(j["time_unit"], p + ".time_unit");
  }

  if (present(doc, "links")) {
    const json& a = array(doc["links"], "links");
    for (size_t k = 0; k < a.size(); ++k) {
      const std::string p = at("links", k);
      LinkF l;
      l.name = text(member(a[k], "name", p), p + ".name");
      l.from = phase_by_name(member(a[k], "from", p), p + ".from", s);
      l.to = phase_by_name(member(a[k], "to", p), p + ".to", s);
      l.fn = parse_graph(member(a[k], "function", p), p + ".function",
                         {Context::link, -1, l.from, l.to, "link '" + l.name + "'"}, s, -1);
      const int m = static_cast<int>(l.fn->outputs.size());
      l.lower = nums(member(a[k], "lower", p), p + ".lower", s, m);
      l.upper = nums(member(a[k], "upper", p), p + ".upper", s, m);
      f.links.push_back(std::move(l));
    }
  }
  if (present(doc, "continuity")) {
    const json& a = array(doc["continuity"], "continuity");
    for (size_t k = 0; k < a.size(); ++k) {
      const std::string p = at("continuity", k);
      FileProblem::ContinuityF c;
      c.from = phase_by_name(member(a[k], "from", p), p + ".from", s);
      c.to = phase_by_name(member(a[k], "to", p), p + ".to", s);
      if (present(a[k], "states")) {
        const json& names = array(a[k]["states"], p + ".states");
        c.states.emplace();
        for (size_t i = 0; i < names.size(); ++i) {
          c.states->push_back(text(names[i], at(p + ".states", i)));
          if (std::count(c.states->begin(), c.states->end(), c.states->back()) > 1)
            fail(at(p + ".states", i), "names '" + c.states->back() + "' a second time");
        }
        if (c.states->empty())
          fail(p + ".states", "must name at least one state (leave it out to link them all)");
      }
      f.continuity.push_back(std::move(c));
    }
  }
  if (present(doc, "control_links")) {
    const json& a = array(doc["control_links"], "control_links");
    for (size_t k = 0; k < a.size(); ++k) {
      const std::string p = at("control_links", k);
      FileProblem::ControlLinkF c;
      c.from = phase_by_name(member(a[k], "from", p), p + ".from", s);
      c.to = phase_by_name(member(a[k], "to", p), p + ".to", s);
      if (present(a[k], "controls")) {
        const json& names = array(a[k]["controls"], p + ".controls");
        for (size_t i = 0; i < names.size(); ++i)
          c.controls.push_back(text(names[i], at(p + ".controls", i)));
      }
      f.control_links.push_back(std::move(c));
    }
  }
  const json& obj = member(doc, "objective", "document");
  const std::string sense = text(member(obj, "sense", "objective"), "objective.sense");
  if (sense != "minimize" && sense != "maximize")
    fail("objective.sense", "must be minimize or maximize, got '" + sense + "'");
  f.maximize = sense == "maximize";
  if (present(obj, "mayer"))
    f.mayer =
        parse_graph(obj["mayer"], "objective.mayer", {Context::objective, -1, -1, -1, "the objective"}, s, 1);
  f.objective_description = text_or(obj, "description", "objective",
                                    f.mayer ? "a function of the endpoints" : "the integral costs");
  if (present(doc, "published_optimum")) {
    const json& po = doc["published_optimum"];
    f.published = parse_num(member(po, "value", "published_optimum"), "published_optimum.value", s);
    f.published_source = text_or(po, "source", "published_optimum", "");
  }
  return f;
}

// ----- building the Problem for a set of settings -----

PrebuiltFunction point_function(const GraphPtr& g, int phase, const Sizes& s, const Settings& settings) {
  const int nx = s.nx[phase], nu = s.nu[phase], np = s.np;
  auto tape = build_tape(
      *g, nx + nu + np + 1,
      [&](const Leaf& l) {
        switch (l.kind) {
          case Leaf::state:
            return l.index;
          case Leaf::control:
            return nx + l.index;
          case Leaf::parameter:
            return nx + nu + l.index;
          default:
            return nx + nu + np;  // time
        }
      },
      settings);
  return {[tape](int, int, int) { return make_tape_function(tape); }};
}

PrebuiltFunction boundary_function(const PieceF& c, int phase, const Sizes& s, const Settings& settings) {
  const int nx = s.nx[phase];
  auto tape = build_tape(
      *c.fn, c.ends == Phase::Ends::both ? 2 * nx + 2 + s.np : nx + 1 + s.np,
      [&](const Leaf& l) {
        const int p0 = c.ends == Phase::Ends::both ? 2 * nx + 2 : nx + 1;
        switch (l.kind) {
          case Leaf::x0:
            return l.index;
          case Leaf::t0:
            return nx;
          case Leaf::xf:
            return c.ends == Phase::Ends::both ? nx + 1 + l.index : l.index;
          case Leaf::tf:
            return c.ends == Phase::Ends::both ? 2 * nx + 1 : nx;
          default:
            return p0 + l.index;  // parameter
        }
      },
      settings);
  return {[tape](int, int, int) { return make_tape_function(tape); }};
}

PrebuiltFunction link_function(const LinkF& k, const Sizes& s, const Settings& settings) {
  const int na = s.nx[k.from], nb = s.nx[k.to];
  auto tape = build_tape(
      *k.fn, na + nb + 2 + s.np,
      [&](const Leaf& l) {
        switch (l.kind) {
          case Leaf::xf:
            return l.index;
          case Leaf::tf:
            return na;
          case Leaf::x0:
            return na + 1 + l.index;
          case Leaf::t0:
            return na + 1 + nb;
          default:
            return na + nb + 2 + l.index;  // parameter
        }
      },
      settings);
  return {[tape](int, int, int) { return make_tape_function(tape); }};
}

Objective objective(const FileProblem& f, const Settings& settings) {
  Objective o;
  o.description = f.objective_description;
  if (!f.mayer) {
    o.make = [](const Problem&, const EndpointLayout&) { return EndpointFunction{}; };
    return o;
  }
  const GraphPtr g = f.mayer;
  // Settings are read now, while `settings` is alive; the tape is built when the layout is known.
  std::vector<double> values(g->nodes.size(), 0.0);
  for (size_t k = 0; k < g->nodes.size(); ++k)
    if (g->nodes[k].leaf && g->nodes[k].l.kind == Leaf::setting)
      values[k] = settings.number(g->nodes[k].l.name);
  o.make = [g, values](const Problem&, const EndpointLayout& layout) {
    auto position_in_layout = [&](const Leaf& l) {
      if (l.kind == Leaf::parameter) return layout.parameter_offset + l.index;
      if (l.kind == Leaf::u0) return layout.control_offsets.at(l.phase) + l.index;
      if (l.kind == Leaf::uf)
        return layout.control_offsets.at(l.phase) + layout.control_sizes.at(l.phase) + l.index;
      const int off = layout.offsets.at(l.phase), nx = layout.sizes.at(l.phase);
      switch (l.kind) {
        case Leaf::x0:
          return off + l.index;
        case Leaf::t0:
          return off + nx;
        case Leaf::xf:
          return off + nx + 1 + l.index;
        default:
          return off + 2 * nx + 1;  // tf
      }
    };
    Graph copy = *g;
    EndpointFunction r;
    for (size_t k = 0; k < copy.nodes.size(); ++k) {
      GraphNode& n = copy.nodes[k];
      if (!n.leaf) continue;
      if (n.l.kind == Leaf::setting) {
        n.l.kind = Leaf::constant;
        n.l.value = values[k];
      } else if (n.l.kind != Leaf::constant) {
        r.inputs.push_back(position_in_layout(n.l));
      }
    }
    std::sort(r.inputs.begin(), r.inputs.end());
    r.inputs.erase(std::unique(r.inputs.begin(), r.inputs.end()), r.inputs.end());
    if (r.inputs.empty()) r.inputs.push_back(0);  // a constant objective still takes an input
    auto tape = build_tape(
        copy, static_cast<int>(r.inputs.size()),
        [&](const Leaf& l) {
          return static_cast<int>(std::lower_bound(r.inputs.begin(), r.inputs.end(), position_in_layout(l)) -
                                  r.inputs.begin());
        },
        Settings{});
    r.fn = make_tape_function(tape);
    return r;
  };
  return o;
}

VariableSpec variable(const VarF& v, const Settings& s) {
  return {v.name, v.lower.get(s, -kInf), v.upper.get(s, kInf), v.scale.get(s, 0.0), v.period.get(s, 0.0),
          v.unit};
}

Problem make_problem(const FileProblem& f, const Settings& settings) {
  for (const auto& c : f.checks) {
    const double v = c.value.get(settings, kFree);
    const double lo = c.lower.get(settings, -kInf), up = c.upper.get(settings, kInf);
    if (!(v >= lo && v <= up)) {
      std::ostringstream m;
      m.precision(10);
      m << c.message << " (got " << v << ")";
      throw InputError(m.str());
    }
  }
  Problem problem;
  const Sizes& s = f.sizes;
  for (const auto& q : f.parameters)
    problem.parameter(q.name, q.lower.get(settings, -kInf), q.upper.get(settings, kInf),
                      q.guess.get(settings, kFree), q.scale.get(settings, 0.0));
  for (size_t i = 0; i < f.phases.size(); ++i) {
    const PhaseF& ph = f.phases[i];
    const int pi = static_cast<int>(i);
    Phase phase(ph.name, point_function(ph.dynamics, pi, s, settings));
    std::vector<VariableSpec> xs, us;
    for (const auto& v : ph.states) xs.push_back(variable(v, settings));
    for (const auto& v : ph.controls) us.push_back(variable(v, settings));
    phase.states(xs).controls(us);
    if (ph.t0)
      phase.initial_time((*ph.t0)[0].get(settings, -kInf), (*ph.t0)[1].get(settings, kInf),
                         (*ph.t0)[2].get(settings, kFree));
    if (ph.tf)
      phase.final_time((*ph.tf)[0].get(settings, -kInf), (*ph.tf)[1].get(settings, kInf),
                       (*ph.tf)[2].get(settings, kFree));
    for (size_t k = 0; k < xs.size(); ++k) {
      if (!ph.x0l[k].null || !ph.x0u[k].null)
        phase.initial_state(xs[k].name, ph.x0l[k].get(settings, xs[k].lower),
                            ph.x0u[k].get(settings, xs[k].upper));
      if (!ph.xfl[k].null || !ph.xfu[k].null)
        phase.final_state(xs[k].name, ph.xfl[k].get(settings, xs[k].lower),
                          ph.xfu[k].get(settings, xs[k].upper));
    }
    for (const auto& c : ph.path)
      phase.path(c.name, point_function(c.fn, pi, s, settings), c.lower.get(settings, -kInf),
                 c.upper.get(settings, kInf));
    for (const auto& c : ph.boundary) {
      const PrebuiltFunction fn = boundary_function(c, pi, s, settings);
      const double lo = c.lower.get(settings, -kInf), up = c.upper.get(settings, kInf);
      if (c.ends == Phase::Ends::initial)
        phase.initial(c.name, fn, lo, up);
      else if (c.ends == Phase::Ends::final)
        phase.final(c.name, fn, lo, up);
      else
        phase.boundary(c.name, fn, lo, up);
    }
    if (ph.integrand) phase.integral_cost(point_function(ph.integrand, pi, s, settings));
    for (const auto& c : ph.integrals)
      phase.integral_constraint(c.name, point_function(c.fn, pi, s, settings), c.lower.get(settings, -kInf),
                                c.upper.get(settings, kInf));
    for (const auto& c : ph.end_points) {
      const PrebuiltFunction fn = point_function(c.fn, pi, s, settings);
      const double lo = c.lower.get(settings, -kInf), up = c.upper.get(settings, kInf);
      if (c.ends == Phase::Ends::initial)
        phase.initial_point(c.name, fn, lo, up);
      else
        phase.final_point(c.name, fn, lo, up);
    }
    for (const auto& c : ph.control_ends) {
      const double lo = c.lower.get(settings, -kInf), up = c.upper.get(settings, kInf);
      if (c.final)
        phase.final_control(c.control, lo, up);
      else
        phase.initial_control(c.control, lo, up);
    }
    for (const auto& c : ph.smoothness) {
      if (c.rate)
        phase.control_rate(c.control, c.rate_lower.get(settings, -kInf), c.rate_upper.get(settings, kInf));
      if (c.continuous || c.rate_continuous) phase.control_continuity(c.control, c.rate_continuous);
    }
    if (!ph.mesh.empty())
      phase.mesh(ph.mesh);
    else if (ph.segments > 0)
      phase.segments(ph.segments);
    if (!ph.degrees.empty()) phase.segment_degrees(ph.degrees);
    if (ph.guess) {
      PhaseTrajectory g;
      g.name = ph.name;
      g.state_names = phase.state_names();
      g.control_names = phase.control_names();
      for (const auto& t : ph.guess->time) g.time.push_back(t.get(settings, kFree));
      for (const auto& row : ph.guess->states) {
        g.states.emplace_back();
        for (const auto& v : row) g.states.back().push_back(v.get(settings, kFree));
      }
      for (const auto& row : ph.guess->controls) {
        g.controls.emplace_back();
        for (const auto& v : row) g.controls.back().push_back(v.get(settings, kFree));
      }
      for (size_t k = 0; k < g.time.size(); ++k)
        if (!std::isfinite(g.time[k]) || (k > 0 && !(g.time[k] > g.time[k - 1])))
          throw InputError("phase '" + ph.name + "': the guess's times must be finite and increasing");
      phase.guess(std::move(g));
    }
    if (ph.time_period) phase.time_period(ph.time_period->get(settings, 0.0));
    if (!ph.time_unit.empty()) phase.time_unit(ph.time_unit);
    problem.add(std::move(phase));
  }
  for (const auto& k : f.links) {
    std::vector<double> lo, up;
    for (const auto& v : k.lower) lo.push_back(v.get(settings, -kInf));
    for (const auto& v : k.upper) up.push_back(v.get(settings, kInf));
    problem.link(s.phases[k.from], s.phases[k.to], k.name, static_cast<int>(k.fn->outputs.size()),
                 link_function(k, s, settings), lo, up);
  }
  for (const auto& c : f.continuity) {
    if (c.states)
      problem.link_continuity(s.phases[c.from], s.phases[c.to], *c.states);
    else
      problem.link_continuity(s.phases[c.from], s.phases[c.to]);
  }
  for (const auto& c : f.control_links) problem.link_controls(s.phases[c.from], s.phases[c.to], c.controls);
  if (f.maximize)
    problem.maximize(objective(f, settings));
  else
    problem.minimize(objective(f, settings));
  if (f.published) {  // null, or NaN for these settings: no published value
    const double v = f.published->get(settings, kFree);
    if (!std::isnan(v)) problem.published_optimum(v, f.published_source);
  }
  return problem;
}

std::set<std::string>& loaded_names() {
  static std::set<std::string> names;
  return names;
}

}  // namespace

ProblemInfo problem_info_from_json(const nlohmann::json& doc, const std::string& origin) {
  try {
    if (!doc.is_object()) fail("document", "must be a JSON object, got " + kind_of(doc));
    const std::string format = text(member(doc, "format", "document"), "format");
    if (format != kProblemFormat) {
      const std::string prefix = "lobatto-problem/";
      if (format.rfind(prefix, 0) == 0)
        fail("format", "'" + format + "' is not a version this lobatto reads (it reads " + kProblemFormat +
                           "); a later version needs a later lobatto");
      fail("format", "'" + format + "' is not a lobatto problem file (expected " + kProblemFormat + ")");
    }
    ProblemInfo info;
    auto f = std::make_shared<const FileProblem>(parse_problem(doc, info));
    info.make = [f](const Settings& s) { return make_problem(*f, s); };
    // Every setting-dependent number once with the defaults: a graph that fails to evaluate or a
    // builder check (crossed bounds, a guess of the wrong size) is reported now, not at the solve.
    info.make(Settings(info.settings));
    return info;
  } catch (const InputError& e) {
    throw InputError(origin + ": " + e.what());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(origin + ": " + e.what());
  }
}

std::string register_problem_json(const std::string& text, const std::string& origin) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(origin + " is not valid JSON: " + e.what());
  }
  ProblemInfo info = problem_info_from_json(doc, origin);
  bool compiled = false;
  for (const auto* e : problem_registry().list())
    if (e->name == info.name && !loaded_names().count(info.name)) compiled = true;
  if (compiled)
    throw InputError(origin + ": a compiled-in problem is named '" + info.name +
                     "'; give this one another name");
  const std::string name = info.name, description = info.description;
  problem_registry().add(name, description, [info] { return info; });
  loaded_names().insert(name);
  return name;
}

std::string register_problem_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read problem file '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return register_problem_json(text.str(), "'" + path + "'");
}

std::string resolve_problem(const std::string& name_or_file) {
  const std::string suffix = ".json";
  if (name_or_file.size() > suffix.size() &&
      name_or_file.compare(name_or_file.size() - suffix.size(), suffix.size(), suffix) == 0)
    return register_problem_file(name_or_file);
  return name_or_file;
}

}  // namespace lobatto
