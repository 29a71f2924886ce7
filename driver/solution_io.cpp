#include "driver/solution_io.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "driver/output_folder.h"
#include "driver/provenance.h"
#include "framework/errors.h"

namespace lobatto {

namespace {
// A phase's declared outputs (Phase::outputs) at its dense samples.
nlohmann::json outputs_json(const Phase& spec, const PhaseTrajectory& dense, const std::vector<double>& p) {
  std::vector<std::string> names, units;
  for (const auto& out : spec.outputs()) {
    names.insert(names.end(), out.names.begin(), out.names.end());
    units.insert(units.end(), out.units.begin(), out.units.end());
  }
  std::vector<std::vector<double>> values;
  for (int k = 0; k < dense.size(); ++k) {
    std::vector<double> row;
    for (const auto& out : spec.outputs()) {
      std::vector<double> v(out.names.size(), 0.0);
      out.f(dense.states[k].data(), dense.controls[k].data(), p.data(), dense.time[k], v.data());
      row.insert(row.end(), v.begin(), v.end());
    }
    values.push_back(std::move(row));
  }
  return {{"names", names}, {"units", units}, {"values", values}};
}
}  // namespace

namespace {

void add_place(nlohmann::json& entry, const MultiplierPlace& p) {
  if (p.family.empty()) return;
  entry["phase"] = p.phase;
  entry["family"] = p.family;
  if (std::isfinite(p.tau)) entry["tau"] = p.tau;
  if (p.density) entry["density"] = true;
  if (std::isfinite(p.weight)) entry["weight"] = p.weight;
}

// multipliers: the rows other than the defects, the defects, the bounds; each with its place
// when it has one (framework/multipliers.h), for a warm start on another mesh.
nlohmann::json multipliers_json(const SolveOutcome& o) {
  using nlohmann::json;
  json constraints = json::array(), defects = json::array(), bounds = json::array();
  if (o.solution_multipliers.empty()) {
    for (const auto& m : o.multipliers) constraints.push_back({{"name", m.name}, {"value", m.value}});
    for (const auto& b : o.bound_multipliers)
      bounds.push_back({{"name", b.name}, {"lower", b.lower}, {"upper", b.upper}});
    return {{"constraints", constraints}, {"defects", defects}, {"bounds", bounds}};
  }
  for (const auto& m : o.solution_multipliers.constraints) {
    json e = {{"name", m.name}, {"value", m.value}};
    add_place(e, m.place);
    (m.defect ? defects : constraints).push_back(std::move(e));
  }
  for (const auto& b : o.solution_multipliers.bounds) {
    json e = {{"name", b.name}, {"lower", b.lower}, {"upper", b.upper}};
    add_place(e, b.place);
    bounds.push_back(std::move(e));
  }
  return {{"constraints", constraints}, {"defects", defects}, {"bounds", bounds}};
}

MultiplierPlace place_of(const nlohmann::json& e) {
  MultiplierPlace p;
  if (!e.contains("family")) return p;
  p.phase = e.at("phase").get<std::string>();
  p.family = e.at("family").get<std::string>();
  if (e.contains("tau") && e["tau"].is_number()) p.tau = e["tau"].get<double>();
  p.density = e.value("density", false);
  if (e.contains("weight") && e["weight"].is_number()) p.weight = e["weight"].get<double>();
  return p;
}

}  // namespace

nlohmann::json solution_json(const SolveOutcome& o) {
  using nlohmann::json;
  json j;
  j["format"] = kSolutionFormat;
  j["problem"] = o.request.problem;
  j["case"] = o.request.case_name;
  j["settings"] = o.settings;
  j["transcription"] = o.transcription;
  j["solver"] = o.request.solver;
  j["status"] = to_string(o.result.status);
  j["message"] = o.result.message;
  j["objective"] = o.objective;
  j["iterations"] = o.result.iterations;
  j["solve_seconds"] = o.result.wall_seconds;
  j["solve_time"] = {{"evaluation_seconds", o.result.eval_seconds},
                     {"derivative_seconds", o.result.derivative_seconds},
                     {"factorization_seconds", o.result.factorization_seconds},
                     {"backsolve_seconds", o.result.backsolve_seconds}};
  j["max_violation"] = o.result.max_violation;
  j["provenance"] = solve_provenance(o.request.solver, o.result.options_in_force);
  if (!o.request.presolve.empty())
    j["presolve"] = {{"name", o.request.presolve},
                     {"violation_before", o.presolve_violation_before},
                     {"violation_after", o.presolve_violation_after}};
  j["nlp"] = {{"variables", o.variables},
              {"constraints", o.constraints},
              {"jacobian_nonzeros", o.jacobian_nonzeros},
              {"hessian_nonzeros", o.hessian_nonzeros}};
  json worst = json::array();
  for (const auto& w : o.worst) worst.push_back({{"name", w.name}, {"value", w.value}});
  j["largest_violations"] = worst;
  json phases = json::array();
  for (size_t i = 0; i < o.trajectory.phases.size(); ++i) {
    const auto& p = o.trajectory.phases[i];
    json ph;
    ph["name"] = p.name;
    ph["segments"] = i < o.segments.size() ? o.segments[i] : 0;
    ph["time"] = p.time;
    ph["state_names"] = p.state_names;
    ph["control_names"] = p.control_names;
    ph["states"] = p.states;
    ph["controls"] = p.controls;
    std::vector<double> mesh;  // segment fractions of the phase: the mesh, to solve on again
    for (const auto& seg : p.segments)
      mesh.push_back((p.time[seg.last] - p.time[seg.first]) / (p.final_time() - p.initial_time()));
    ph["mesh"] = mesh;
    std::vector<int> degrees;  // of the Radau segments: the mesh's other half
    for (const auto& seg : p.segments)
      if (seg.radau) degrees.push_back(seg.last - seg.first);
    if (!degrees.empty() && degrees.size() == p.segments.size()) ph["degrees"] = degrees;
    if (!p.costates.empty()) {
      ph["costates"] = p.costates;
      ph["hamiltonian"] = p.hamiltonian;
    }
    if (static_cast<int>(i) < o.problem.num_phases()) {
      const Phase& spec = o.problem.phase(static_cast<int>(i));
      std::vector<std::string> su, cu;
      for (const auto& v : spec.state_specs()) su.push_back(v.unit);
      for (const auto& v : spec.control_specs()) cu.push_back(v.unit);
      ph["time_unit"] = spec.time_unit();
      ph["state_units"] = su;
      ph["control_units"] = cu;
      if (!o.problem.time_axis_name().empty())
        ph["common_time"] = {{"scale", spec.common_time_scale()}, {"offset", spec.common_time_offset()}};
      if (i < o.dense.size() && !spec.outputs().empty())
        ph["outputs"] = outputs_json(spec, o.dense[i], o.trajectory.parameters);
    }
    if (i < o.dense.size())
      ph["dense"] = {
          {"time", o.dense[i].time}, {"states", o.dense[i].states}, {"controls", o.dense[i].controls}};
    for (const auto& v : o.verification)
      if (v.phase == p.name && !v.simulated_time.empty())
        ph["simulation"] = {{"time", v.simulated_time}, {"states", v.simulated_states}};
    phases.push_back(ph);
  }
  j["phases"] = phases;
  if (!o.problem.time_axis_name().empty())
    j["time_axis"] = {{"name", o.problem.time_axis_name()}, {"unit", o.problem.time_axis_unit()}};
  j["parameters"] = o.trajectory.parameters;
  json ver = json::object();
  for (const auto& v : o.verification) {
    json e = json::object(), f = json::object();
    for (size_t k = 0; k < v.states.size(); ++k) {
      e[v.states[k]] = v.max_error[k];
      f[v.states[k]] = v.final_error[k];
    }
    ver[v.phase] = {{"max_abs_error", e}, {"final_abs_error", f}};
  }
  j["verification"] = ver;
  json links = json::array();
  for (const auto& l : o.link_verification)
    links.push_back({{"name", l.name}, {"from", l.from}, {"to", l.to}, {"violation", l.violation}});
  j["link_verification"] = links;
  j["multipliers"] = multipliers_json(o);
  if (!o.warm_start.empty()) j["warm_start"] = {{"multipliers", o.warm_start}};
  j["summary"] = o.summary;
  if (o.refinement) {
    json passes = json::array();
    for (const auto& p : o.refinement->passes)
      passes.push_back({{"pass", p.pass},
                        {"segments", p.segments},
                        {"max_error", p.max_error},  // (a diverged re-integration: null)
                        {"objective", p.objective},
                        {"iterations", p.iterations},
                        {"status", to_string(p.status)},
                        {"seconds", p.seconds}});
    j["refinement"] = {{"tolerance", o.refinement->tolerance},
                       {"max_passes", o.refinement->max_passes},
                       {"met", o.refinement->met},
                       {"passes", passes}};
  }
  return j;
}

namespace {
// A number of the file, or NaN for the null a non-finite number is written as.
double number_of(const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; }

// "name [unit]", or the name alone without a unit.
std::string column(const std::string& name, const nlohmann::json& units, size_t i) {
  const std::string u =
      units.is_array() && i < units.size() && units[i].is_string() ? units[i].get<std::string>() : "";
  return u.empty() ? name : name + " [" + u + "]";
}

// The header of a phase's CSVs: time, states, controls (with their units), then `extra`.
std::string csv_header(const nlohmann::json& ph, const nlohmann::json& extra_names = nullptr,
                       const nlohmann::json& extra_units = nullptr) {
  const nlohmann::json none = nlohmann::json::array();
  std::string h = column("time", nlohmann::json::array({ph.value("time_unit", "")}), 0);
  const auto& su = ph.contains("state_units") ? ph["state_units"] : none;
  const auto& cu = ph.contains("control_units") ? ph["control_units"] : none;
  for (size_t i = 0; i < ph.at("state_names").size(); ++i)
    h.append(",").append(column(ph["state_names"][i], su, i));
  for (size_t i = 0; i < ph.at("control_names").size(); ++i)
    h.append(",").append(column(ph["control_names"][i], cu, i));
  if (extra_names.is_array())
    for (size_t i = 0; i < extra_names.size(); ++i)
      h.append(",").append(column(extra_names[i], extra_units, i));
  return h.append("\n");
}

// A phase's dense output as CSV: the columns of its CSV of points, then its outputs.
std::string dense_csv(const nlohmann::json& ph) {
  std::ostringstream csv;
  csv.precision(17);
  const bool outputs = ph.contains("outputs");
  csv << csv_header(ph, outputs ? ph["outputs"].at("names") : nlohmann::json(),
                    outputs ? ph["outputs"].at("units") : nlohmann::json());
  const auto& d = ph.at("dense");
  const auto& time = d.at("time");
  for (size_t k = 0; k < time.size(); ++k) {
    csv << number_of(time[k]);
    for (const auto& v : d.at("states").at(k)) csv << "," << number_of(v);
    for (const auto& v : d.at("controls").at(k)) csv << "," << number_of(v);
    if (outputs)
      for (const auto& v : ph["outputs"].at("values").at(k)) csv << "," << number_of(v);
    csv << "\n";
  }
  return csv.str();
}

// Every phase's dense samples on the common time axis: the axis, the phase, then the states when
// every phase has the same, and the outputs that every phase has by name with the same unit (the
// lunar transfer: its ECI position and velocity in km and km/s; its phases' elements are each
// about another body).
std::string trajectory_csv(const nlohmann::json& j) {
  struct Column {
    std::string name, unit;
    bool operator==(const Column&) const = default;
  };
  // The states count only when every phase has the same ones in the same units (one state space,
  // as phases joined by continuity have); otherwise a namesake may mean another thing.
  bool same_states = true;
  for (const auto& ph : j.at("phases"))
    same_states =
        same_states && ph.at("state_names") == j["phases"][0].at("state_names") &&
        ph.value("state_units", nlohmann::json()) == j["phases"][0].value("state_units", nlohmann::json());
  const auto columns_of = [same_states](const nlohmann::json& ph) {
    std::vector<Column> c;
    const nlohmann::json none = nlohmann::json::array();
    const auto& su = ph.contains("state_units") ? ph["state_units"] : none;
    for (size_t i = 0; i < ph.at("state_names").size(); ++i)
      c.push_back({same_states ? ph["state_names"][i].get<std::string>() : std::string(),
                   i < su.size() ? su[i].get<std::string>() : ""});
    if (ph.contains("outputs"))
      for (size_t i = 0; i < ph["outputs"].at("names").size(); ++i)
        c.push_back({ph["outputs"]["names"][i], ph["outputs"]["units"].at(i)});
    return c;
  };
  const auto& phases = j.at("phases");
  std::vector<Column> shared = columns_of(phases.at(0));
  for (const auto& ph : phases) {
    const auto c = columns_of(ph);
    std::erase_if(shared, [&c](const Column& s) { return std::find(c.begin(), c.end(), s) == c.end(); });
  }
  std::erase_if(shared, [](const Column& s) { return s.name.empty(); });
  std::ostringstream csv;
  csv.precision(17);
  const auto& axis = j.at("time_axis");
  csv << column(axis.at("name"), nlohmann::json::array({axis.value("unit", "")}), 0) << ",phase";
  for (const auto& s : shared) csv << "," << (s.unit.empty() ? s.name : s.name + " [" + s.unit + "]");
  csv << "\n";
  for (const auto& ph : phases) {
    const auto c = columns_of(ph);
    std::vector<size_t> index;
    for (const auto& s : shared) index.push_back(std::find(c.begin(), c.end(), s) - c.begin());
    const double scale = ph.at("common_time").at("scale"), offset = ph["common_time"].at("offset");
    const auto& d = ph.at("dense");
    const size_t nx = ph.at("state_names").size();
    for (size_t k = 0; k < d.at("time").size(); ++k) {
      csv << offset + scale * number_of(d["time"].at(k)) << "," << ph.at("name").get<std::string>();
      for (size_t i : index)
        csv << "," << number_of(i < nx ? d["states"].at(k).at(i) : ph["outputs"]["values"].at(k).at(i - nx));
      csv << "\n";
    }
  }
  return csv.str();
}

bool is_converged_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) return false;
  try {
    nlohmann::json j;
    f >> j;
    return j.value("status", "") == "optimal";
  } catch (...) {
    return false;
  }
}
}  // namespace

void write_solution(const SolveOutcome& o, const std::string& dir) {
  write_solution_json(solution_json(o), dir);
}

std::string write_solution_keeping_converged(const SolveOutcome& o, const std::string& dir, bool force) {
  const std::string target = dir + "/solution.json";
  if (!o.converged() && !force && is_converged_file(target)) {
    write_solution(o, dir + "/failed");
    return dir + "/failed/solution.json";
  }
  write_solution(o, dir);
  return target;
}

namespace {
void write_solution_files(const nlohmann::json& solution, const std::string& dir);
}  // namespace

void write_solution_json(const nlohmann::json& solution, const std::string& dir) {
  try {
    write_solution_files(solution, dir);
  } catch (const nlohmann::json::exception& e) {  // a file read back and edited (Solution.save)
    throw InputError("the solution is not complete enough to write: " + std::string(e.what()));
  }
}

namespace {
// The files of write_solution_json (which turns a json exception into an InputError).
void write_solution_files(const nlohmann::json& solution, const std::string& dir) {
  const Trajectory t = trajectory_from_json(solution, "the solution");
  check_output_folder(dir);
  const OutputLock lock(dir);  // another solve into this folder writes its set before or after
  remove_orphaned_temporaries(dir);
  // Every file is written before any replaces its predecessor (a full disk replaces none), then
  // renamed CSVs first, solution.json last listing them with their checksums: a reader pairs a CSV
  // with the solution only when they match, so a set cut short by a kill never passes for one run's.
  StagedFiles staged;
  nlohmann::json files = nlohmann::json::object();
  for (size_t ip = 0; ip < t.phases.size(); ++ip) {
    const PhaseTrajectory& p = t.phases[ip];
    std::ostringstream csv;
    csv.precision(17);
    csv << csv_header(solution["phases"][ip]);
    for (int k = 0; k < p.size(); ++k) {
      csv << p.time[k];
      for (double v : p.states[k]) csv << "," << v;
      for (double v : p.controls[k]) csv << "," << v;
      csv << "\n";
    }
    staged.stage(dir + "/" + p.name + ".csv", csv.str());
    files[p.name + ".csv"] = {{"bytes", csv.str().size()}, {"fnv1a64", fnv1a64(csv.str())}};
  }
  for (const auto& ph : solution.at("phases")) {
    if (!ph.contains("dense")) continue;
    const std::string csv = dense_csv(ph);
    const std::string name = ph.at("name").get<std::string>() + "-dense.csv";
    staged.stage(dir + "/" + name, csv);
    files[name] = {{"bytes", csv.size()}, {"fnv1a64", fnv1a64(csv)}};
  }
  bool common = solution.contains("time_axis") && !solution.at("phases").empty();
  for (const auto& ph : solution.at("phases"))
    common = common && ph.contains("dense") && ph.contains("common_time");
  if (common) {
    const std::string csv = trajectory_csv(solution);
    staged.stage(dir + "/trajectory.csv", csv);
    files["trajectory.csv"] = {{"bytes", csv.size()}, {"fnv1a64", fnv1a64(csv)}};
  }
  nlohmann::json j = solution;
  j["files"] = files;
  staged.stage(dir + "/solution.json", j.dump(1) + "\n");
  staged.publish();
}
}  // namespace

std::vector<std::vector<double>> mesh_from_json(const nlohmann::json& j, const std::string& path) {
  std::vector<std::vector<double>> mesh;
  try {
    for (const auto& ph : j.at("phases")) mesh.push_back(ph.at("mesh").get<std::vector<double>>());
  } catch (const nlohmann::json::exception& e) {
    throw InputError("'" + path + "' has no mesh: " + e.what());
  }
  if (mesh.empty()) throw InputError("'" + path + "' has no phases, so no mesh");
  for (const auto& m : mesh)
    if (m.empty()) throw InputError("'" + path + "' has a phase with an empty mesh");
  return mesh;
}

std::vector<std::vector<int>> mesh_degrees_from_json(const nlohmann::json& j, const std::string& path) {
  std::vector<std::vector<int>> degrees;
  bool any = false;
  try {
    for (const auto& ph : j.at("phases")) {
      degrees.push_back(ph.contains("degrees") ? ph["degrees"].get<std::vector<int>>() : std::vector<int>{});
      const auto& mesh = ph.at("mesh");
      if (!degrees.back().empty() && degrees.back().size() != mesh.size())
        throw InputError("'" + path + "': a phase has " + std::to_string(mesh.size()) +
                         " mesh fractions and " + std::to_string(degrees.back().size()) + " degrees");
      any = any || !degrees.back().empty();
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError("'" + path + "' has no valid mesh degrees: " + e.what());
  }
  return any ? degrees : std::vector<std::vector<int>>{};
}

std::vector<std::vector<double>> read_mesh(const std::string& path) {
  return mesh_from_json(read_solution_file(path), path);
}

std::vector<std::vector<int>> read_mesh_degrees(const std::string& path) {
  return mesh_degrees_from_json(read_solution_file(path), path);
}

nlohmann::json read_solution_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw InputError("cannot read '" + path + "'");
  nlohmann::json j;
  try {
    f >> j;  // a read error (a directory opens) is a std::ios_base::failure, not a json exception
  } catch (const std::exception& e) {
    throw InputError("'" + path + "' is not valid JSON: " + e.what());
  }
  return j;
}

Trajectory read_trajectory(const std::string& path) {
  return trajectory_from_json(read_solution_file(path), "'" + path + "'");
}

Trajectory trajectory_from_json(const nlohmann::json& j, const std::string& origin) {
  // (not j.value(): that throws a json type_error for a document or "format" of another type)
  if (!j.is_object() || !j.contains("format") ||
      (j["format"] != kSolutionFormat && j["format"] != kSolutionFormatV1))
    throw InputError(origin + " is not a " + std::string(kSolutionFormat) + " (or " + kSolutionFormatV1 +
                     ") file");
  Trajectory t;
  try {
    for (const auto& ph : j.at("phases")) {
      PhaseTrajectory p;
      p.name = ph.at("name");
      p.time = ph.at("time").get<std::vector<double>>();
      p.state_names = ph.at("state_names").get<std::vector<std::string>>();
      p.control_names = ph.at("control_names").get<std::vector<std::string>>();
      p.states = ph.at("states").get<std::vector<std::vector<double>>>();
      p.controls = ph.at("controls").get<std::vector<std::vector<double>>>();
      t.phases.push_back(std::move(p));
    }
    if (j.contains("parameters")) t.parameters = j["parameters"].get<std::vector<double>>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(origin + " is not a complete solution: " + e.what());
  }
  for (const auto& p : t.phases)
    if (p.time.empty() || p.states.size() != p.time.size() || p.controls.size() != p.time.size())
      throw InputError(origin + ": phase '" + p.name + "' has time, states and controls of unequal length");
  // A short row would be read past by the warm start's interpolation.
  for (const auto& p : t.phases) {
    for (const auto& row : p.states)
      if (row.size() != p.state_names.size())
        throw InputError(origin + ": phase '" + p.name + "' has a state row of " +
                         std::to_string(row.size()) + " values for " + std::to_string(p.state_names.size()) +
                         " states");
    for (const auto& row : p.controls)
      if (row.size() != p.control_names.size())
        throw InputError(origin + ": phase '" + p.name + "' has a control row of " +
                         std::to_string(row.size()) + " values for " +
                         std::to_string(p.control_names.size()) + " controls");
  }
  return t;
}

SolutionMultipliers multipliers_from_json(const nlohmann::json& j, const std::string& origin) {
  SolutionMultipliers m;
  if (!j.is_object() || !j.contains("multipliers") || !j["multipliers"].contains("defects")) return m;
  try {
    const auto& all = j["multipliers"];
    // In the NLP's order: the defects of every phase come before its other rows, but the order
    // matters only to recognise the same NLP, which compares the names in order.
    for (const char* kind : {"defects", "constraints"})
      for (const auto& e : all.at(kind))
        m.constraints.push_back({e.at("name").get<std::string>(), number_of(e.at("value")), place_of(e),
                                 std::string(kind) == "defects"});
    for (const auto& e : all.at("bounds"))
      m.bounds.push_back(
          {e.at("name").get<std::string>(), number_of(e.at("lower")), number_of(e.at("upper")), place_of(e)});
  } catch (const nlohmann::json::exception& e) {
    throw InputError(origin + ": its multipliers are not complete: " + e.what());
  }
  for (const auto& c : m.constraints)
    if (!std::isfinite(c.value)) return {};  // (a failed solve's): no warm start from them
  return m;
}

SolutionMultipliers read_multipliers(const std::string& path) {
  return multipliers_from_json(read_solution_file(path), "'" + path + "'");
}

}  // namespace lobatto
