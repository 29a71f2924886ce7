// Compatibility: this header moved to driver/output_folder.h (docs/architecture.md, "Migration"). It lives
// in compat/ and is installed as framework/output_folder.h, so that code written against the old path keeps
// compiling while framework/ itself never includes a layer above it.
#pragma once

#include "driver/output_folder.h"
