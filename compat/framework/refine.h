// Compatibility: this header moved to driver/refine.h (docs/architecture.md, "Migration"). It lives
// in compat/ and is installed as framework/refine.h, so that code written against the old path keeps
// compiling while framework/ itself never includes a layer above it.
#pragma once

#include "driver/refine.h"
