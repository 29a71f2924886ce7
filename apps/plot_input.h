// What `lobatto plot` reads from a solution.json (docs/solution-format.md): the trajectory at its
// points and, each where the file has it (older files have none), the dense output, the
// verification re-integration, costates and Hamiltonian, units and the common time axis.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "framework/trajectory.h"

namespace lobatto {

struct PlotPhase {
  std::string time_unit;                                // of the phase's own time ("" if undeclared)
  std::vector<std::string> state_units, control_units;  // as state_names / control_names; "" none
  double time_scale = 1.0, time_offset = 0.0;           // common time = offset + scale * time
  bool has_dense = false;
  std::vector<double> simulation_time;                 // empty: no simulation in the file
  std::vector<std::vector<double>> simulation_states;  // [sample][state]
};

struct PlotInput {
  nlohmann::json file;
  Trajectory points;  // at the points, with the costates and Hamiltonian where given
  // From each phase's dense output where the file has it, else the points themselves (drawn
  // straight between them: a file read back has no segments to interpolate with).
  Trajectory dense;
  std::vector<PlotPhase> phases;
  bool common_time = false;  // the file's time_axis (with every phase's common_time)
  std::string common_time_label;
  bool any_dense() const;
  // The time axis's text for phase i: the common axis when there is one, else the phase's time.
  std::string time_label(size_t i) const;
  // Phase i's own time t on the plots' time axis.
  double plot_time(size_t i, double t) const;
};

// InputError for an unreadable or malformed file (a dense or simulation block whose sizes do not
// match its names is malformed).
PlotInput read_plot_input(const std::string& path);

// "name, unit", or the name alone when the unit is empty.
std::string with_unit(const std::string& name, const std::string& unit);

}  // namespace lobatto
