// Where each of a phase's defect rows, path rows and point variables sits along the phase, for
// carrying multipliers to another mesh (framework/multipliers.h). Internal to transcriptions/
// (CollocationNlp).
#pragma once

#include <vector>

#include "framework/multipliers.h"
#include "framework/phase.h"
#include "transcriptions/internal/phase_layout.h"

namespace lobatto::collocation {

// Fills the places of the phase's defect and path rows (rows[j] for NLP row j) and of its state
// and control variables (variables[i]): a defect at its collocation point (the trapezoid's at
// its segment's middle), a density; a path row or an interior point's variable at its point, a
// share. The variables of the phase's first and last points are families of one point each
// (their bounds hold the boundary conditions, not a density along the phase).
void place_phase_rows_and_variables(const Phase& phase, const PhaseLayout& layout,
                                    std::vector<MultiplierPlace>& rows,
                                    std::vector<MultiplierPlace>& variables);

}  // namespace lobatto::collocation
