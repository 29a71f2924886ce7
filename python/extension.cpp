// lobatto._lobatto: the engine as the Python package sees it. Problems arrive as problem-file JSON
// (framework/problem_file.h) and solve requests as the CLI's own flags, so that every check and
// every message is the CLI's; the package's Python code (python/lobatto/) builds both.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "driver/arguments.h"
#include "driver/provenance.h"
#include "driver/refine.h"
#include "driver/solution_io.h"
#include "driver/solve.h"
#include "framework/errors.h"
#include "framework/interrupt.h"
#include "framework/problem_file.h"

namespace py = pybind11;
using namespace lobatto;

namespace {

py::dict problem_dict(const std::string& name, const ProblemInfo& info, const std::string& description) {
  py::dict d;
  d["name"] = name;
  d["description"] = info.description.empty() ? description : info.description;
  py::list settings;
  for (const auto& s : info.settings) {
    py::dict e;
    e["name"] = s.name;
    e["default"] = s.default_value;
    e["description"] = s.description;
    settings.append(e);
  }
  d["settings"] = settings;
  py::list cases;
  for (const auto& c : info.cases) {
    py::dict e;
    e["name"] = c.name;
    e["description"] = c.description;
    e["settings"] = c.settings;
    cases.append(e);
  }
  d["cases"] = cases;
  d["default_transcription"] = info.default_transcription;
  return d;
}

std::string text_of(const py::handle& v) { return py::str(v).cast<std::string>(); }

// The request as the flags `lobatto solve` takes, applied by the CLI's own parser.
struct ParsedRequest {
  SolveRequest request;
  RefineOptions refine;
};

ParsedRequest parse_request(const py::dict& d) {
  ParsedRequest r;
  r.refine.tolerance = 0;
  std::vector<std::string> flags;
  auto flag = [&](const std::string& f, const std::string& v) {
    flags.push_back(f);
    flags.push_back(v);
  };
  for (const auto& [key_handle, value] : d) {
    const std::string key = text_of(key_handle);
    if (value.is_none()) continue;
    if (key == "problem") {
      r.request.problem = text_of(value);
    } else if (key == "case") {
      flag("--case", text_of(value));
    } else if (key == "settings") {
      for (const auto& [k, v] : value.cast<py::dict>()) flag("--set", text_of(k) + "=" + text_of(v));
    } else if (key == "options") {
      for (const auto& [k, v] : value.cast<py::dict>())
        flag("--solver-option", text_of(k) + "=" + text_of(v));
    } else if (key == "transcription") {
      flag("--transcription", text_of(value));
    } else if (key == "solver") {
      flag("--solver", text_of(value));
    } else if (key == "presolve") {
      flag("--presolve", text_of(value));
    } else if (key == "segments") {
      std::string list;
      for (const auto& n : value.cast<py::list>()) list += (list.empty() ? "" : ",") + text_of(n);
      flag("--segments", list);
    } else if (key == "refine") {
      if (value.cast<double>() > 0) flag("--refine", text_of(value));
    } else if (key == "refine_degrees") {
      flag("--refine-degrees", text_of(value));
    } else if (key == "refine_passes") {
      flag("--refine-passes", text_of(value));
    } else if (key == "threads") {
      flag("--threads", text_of(value));
    } else if (key == "dense") {
      flag("--dense", text_of(value));
    } else if (key == "verify") {
      if (!value.cast<bool>()) flags.push_back("--no-verify");
    } else if (key == "scaling") {
      r.request.scaling = value.cast<bool>();
    } else if (key == "quiet") {
      r.request.solver_options.quiet = value.cast<bool>();
    } else if (key == "guess") {
      r.request.guess = trajectory_from_json(nlohmann::json::parse(text_of(value)), "the guess");
    } else if (key == "warm_start") {
      const nlohmann::json j = nlohmann::json::parse(text_of(value));
      r.request.guess = trajectory_from_json(j, "the warm start");
      r.request.start_multipliers = multipliers_from_json(j, "the warm start");
      if (r.request.start_multipliers->empty())
        throw InputError(
            "warm_start: the solution has no multipliers of every row (written before they were, "
            "or by a back end without them); guess= starts from its states and controls");
    } else if (key == "refine_objective") {
      flag("--refine-objective", text_of(value));
    } else if (key == "refine_warm_start") {
      if (!value.cast<bool>()) flags.push_back("--no-warm-start");
    } else {
      throw InputError(
          "unknown solve option '" + key +
          "'; valid: problem, case, settings, transcription, segments, solver, options, guess, warm_start, "
          "refine, refine_passes, refine_degrees, refine_objective, refine_warm_start, threads, dense, "
          "verify, "
          "scaling, presolve, quiet");
    }
  }
  for (size_t i = 0; i < flags.size(); ++i) {
    const std::string f = flags[i];
    auto value = [&]() -> std::string { return flags.at(++i); };
    if (!apply_request_flag(f, value, r.request, r.refine)) throw std::logic_error("flag " + f);
  }
  if (r.request.problem.empty()) throw InputError("solve needs a problem name; 'lobatto list' shows them");
  validate(r.request);
  return r;
}

}  // namespace

PYBIND11_MODULE(_lobatto, m) {
  m.doc() = "lobatto's engine: problem registration, solves and the CLI's commands";
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  // provenance's command_line: the Python process's (its interpreter, then sys.argv)
  {
    const py::module_ sys = py::module_::import("sys");
    std::vector<std::string> args = {py::str(sys.attr("executable"))};
    if (py::hasattr(sys, "argv"))
      for (const auto& a : sys.attr("argv")) args.push_back(py::str(a));
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    set_command_line(static_cast<int>(argv.size()), argv.data());
  }

  m.def("problems", [] {
    py::list r;
    for (const auto* e : problem_registry().list())
      r.append(problem_dict(e->name, e->factory(), e->description));
    return r;
  });
  m.def(
      "register_problem", [](const std::string& text) { return register_problem_json(text, "the problem"); },
      py::arg("json_text"));

  py::class_<SolveOutcome, std::shared_ptr<SolveOutcome>>(m, "Outcome")
      .def("json", [](const SolveOutcome& o) { return solution_json(o).dump(1); })
      .def_property_readonly("converged", &SolveOutcome::converged)
      .def("summary_text", [](const SolveOutcome& o) { return summary_text(o); })
      .def(
          "save",
          [](const SolveOutcome& o, const std::string& dir, bool force) {
            return write_solution_keeping_converged(o, dir, force);  // as `lobatto solve --out DIR`
          },
          py::arg("dir"), py::arg("force") = false);

  m.def(
      "solve",
      [](const py::dict& request) {
        ParsedRequest r = parse_request(request);
        auto outcome = std::make_shared<SolveOutcome>();
        {
          py::gil_scoped_release release;
          InterruptScope interrupt;  // Ctrl-C stops the solve and keeps its last iterate, as in the CLI
          if (r.refine.tolerance > 0)
            *outcome = solve_refined(r.request, r.refine).outcome;
          else
            *outcome = solve(r.request);
        }
        return outcome;
      },
      py::arg("request"));

  m.def(
      "save_solution",
      [](const std::string& text, const std::string& dir) {
        nlohmann::json j;
        try {
          j = nlohmann::json::parse(text);
        } catch (const nlohmann::json::parse_error& e) {
          throw InputError(std::string("the solution is not valid JSON: ") + e.what());
        }
        write_solution_json(j, dir);
      },
      py::arg("json_text"), py::arg("dir"));

  m.def(
      "run",
      [](const std::vector<std::string>& args) {
        py::gil_scoped_release release;
        return run_command(args);
      },
      py::arg("args"));
}
