// Compatibility: this header moved to driver/refine.h (docs/architecture.md, "Migration"). Code
// written against the old path keeps compiling; the library's own files include the new one.
#pragma once

#include "driver/refine.h"
