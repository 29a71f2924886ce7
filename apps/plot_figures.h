// The figures of `lobatto plot` (apps/plot_command.cpp), built from what apps/plot_input.h read:
// per phase the states, the controls and (when the file has them) the costates against time, and
// the problem's own series (Problem::series) when it defines any.
#pragma once

#include <string>
#include <vector>

#include "apps/gnuplot.h"
#include "apps/plot_input.h"
#include "framework/problem.h"

namespace lobatto {

// states-<phase> and controls-<phase>: a panel per variable, the solution drawn from the dense
// output (straight between the points when the file has none), its points marked, and the
// verification re-integration when the file has it.
std::vector<gnuplot::Figure> history_figures(const PlotInput& in, const std::string& title);
// costates-<phase>: a panel per costate and one for the Hamiltonian, at the points.
std::vector<gnuplot::Figure> costate_figures(const PlotInput& in, const std::string& title);
// The series' figures: positions as trajectories (with the central body to scale when a
// `body_radius` series gives its radius, and the frame named by a `frame` series' label), the
// others as time histories grouped by name, one panel per phase.
std::vector<gnuplot::Figure> series_figures(const std::vector<Problem::Series>& all,
                                            const std::string& title);

namespace plot {
std::string number(double v);             // "%.10g", NaN for a non-finite value
std::string block(const std::string& s);  // a data-block name from arbitrary text
}  // namespace plot

}  // namespace lobatto
