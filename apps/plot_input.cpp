#include "apps/plot_input.h"

#include <fstream>

#include "driver/solution_io.h"
#include "framework/errors.h"

namespace lobatto {

namespace {

using nlohmann::json;
using Rows = std::vector<std::vector<double>>;

std::vector<std::string> units(const json& ph, const char* key, size_t n, const std::string& origin) {
  if (!ph.contains(key)) return std::vector<std::string>(n);
  auto u = ph[key].get<std::vector<std::string>>();
  if (u.size() != n)
    throw InputError(origin + ": " + key + " has " + std::to_string(u.size()) + " entries for " +
                     std::to_string(n) + " names");
  return u;
}

// rows [sample][k] of `width` values each, one per time.
void check_rows(const Rows& rows, size_t samples, size_t width, const std::string& what) {
  if (rows.size() != samples)
    throw InputError(what + " has " + std::to_string(rows.size()) + " rows for " + std::to_string(samples) +
                     " times");
  for (const auto& r : rows)
    if (r.size() != width)
      throw InputError(what + " has a row of " + std::to_string(r.size()) + " values for " +
                       std::to_string(width) + " names");
}

}  // namespace

bool PlotInput::any_dense() const {
  for (const auto& p : phases)
    if (p.has_dense) return true;
  return false;
}

std::string PlotInput::time_label(size_t i) const {
  return common_time ? common_time_label : with_unit("time", phases.at(i).time_unit);
}

double PlotInput::plot_time(size_t i, double t) const {
  const auto& p = phases.at(i);
  return common_time ? p.time_offset + p.time_scale * t : t;
}

std::string with_unit(const std::string& name, const std::string& unit) {
  return unit.empty() ? name : name + ", " + unit;
}

PlotInput read_plot_input(const std::string& path) {
  PlotInput in;
  {
    std::ifstream f(path);
    if (!f) throw InputError("cannot read '" + path + "'");
    try {
      f >> in.file;
    } catch (const std::exception& e) {
      throw InputError("'" + path + "' is not valid JSON: " + e.what());
    }
  }
  const std::string origin = "'" + path + "'";
  in.points = trajectory_from_json(in.file, origin);
  in.dense = in.points;
  const json& phases = in.file.at("phases");
  try {
    if (in.file.contains("time_axis")) {
      const json& axis = in.file["time_axis"];
      const std::string name = axis.value("name", "time"), unit = axis.value("unit", "");
      // "days since lunar perigee" says its unit ("day") already: its first word is the unit's plural
      const std::string first = name.substr(0, name.find(' '));
      in.common_time_label =
          !unit.empty() && (first == unit || first == unit + "s") ? name : with_unit(name, unit);
      in.common_time = true;
    }
    for (size_t i = 0; i < phases.size(); ++i) {
      const json& ph = phases[i];
      auto& pt = in.points.phases[i];
      const std::string where = origin + ", phase '" + pt.name + "'";
      PlotPhase p;
      p.time_unit = ph.value("time_unit", "");
      p.state_units = units(ph, "state_units", pt.state_names.size(), where);
      p.control_units = units(ph, "control_units", pt.control_names.size(), where);
      if (ph.contains("common_time")) {
        p.time_scale = ph["common_time"].at("scale").get<double>();
        p.time_offset = ph["common_time"].at("offset").get<double>();
      } else {
        in.common_time = false;  // one phase without it: no common axis for any
      }
      if (ph.contains("costates") && ph.contains("hamiltonian")) {
        pt.costates = ph["costates"].get<Rows>();
        pt.hamiltonian = ph["hamiltonian"].get<std::vector<double>>();
        check_rows(pt.costates, pt.time.size(), pt.state_names.size(), where + " costates");
        if (pt.hamiltonian.size() != pt.time.size())
          throw InputError(where + ": hamiltonian has " + std::to_string(pt.hamiltonian.size()) +
                           " values for " + std::to_string(pt.time.size()) + " points");
      }
      if (ph.contains("dense")) {
        auto& d = in.dense.phases[i];
        d.time = ph["dense"].at("time").get<std::vector<double>>();
        d.states = ph["dense"].at("states").get<Rows>();
        d.controls = ph["dense"].at("controls").get<Rows>();
        d.derivatives.clear();
        d.segments.clear();
        if (d.time.size() < 2) throw InputError(where + ": dense output of fewer than 2 samples");
        check_rows(d.states, d.time.size(), d.state_names.size(), where + " dense states");
        check_rows(d.controls, d.time.size(), d.control_names.size(), where + " dense controls");
        p.has_dense = true;
      }
      if (ph.contains("simulation")) {
        p.simulation_time = ph["simulation"].at("time").get<std::vector<double>>();
        p.simulation_states = ph["simulation"].at("states").get<Rows>();
        check_rows(p.simulation_states, p.simulation_time.size(), pt.state_names.size(),
                   where + " simulation");
      }
      in.phases.push_back(std::move(p));
    }
  } catch (const json::exception& e) {
    throw InputError(origin + " has a malformed plot field: " + e.what());
  }
  return in;
}

}  // namespace lobatto
