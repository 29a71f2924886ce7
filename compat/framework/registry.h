// Compatibility: the registries now live with their layers (docs/architecture.md, "Migration"):
// problems in framework/problem_registry.h, transcriptions in transcriptions/transcription_registry.h,
// back ends in solvers/solver_registry.h. This header lives in compat/ and is installed as
// framework/registry.h, so that code written against it keeps compiling.
#pragma once

#include "framework/problem_registry.h"
#include "solvers/solver_registry.h"
#include "transcriptions/transcription_registry.h"
