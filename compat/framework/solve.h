// Compatibility: this header moved to driver/solve.h (docs/architecture.md, "Migration"). It lives
// in compat/ and is installed as framework/solve.h, so that code written against the old path keeps
// compiling while framework/ itself never includes a layer above it.
#pragma once

#include "driver/solve.h"
