// Presolves by name (--presolve): a step that moves the scaled starting point before the back
// end runs; each registers itself from its own file with LOBATTO_REGISTER_PRESOLVE.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "framework/named_registry.h"
#include "framework/nlp.h"

namespace lobatto {

// (nlp, x0, quiet, *violation_before, *violation_after) -> the new starting point.
using Presolve = std::function<std::vector<double>(Nlp&, const std::vector<double>&, bool, double*, double*)>;
Registry<Presolve>& presolve_registry();
// Throws InputError naming the registered presolves.
const Presolve& find_presolve(const std::string& name);

}  // namespace lobatto

#define LOBATTO_REGISTER_PRESOLVE(name, description, presolve)    \
  static const bool LOBATTO_CONCAT(lobatto_presolve_, __LINE__) = \
      ::lobatto::presolve_registry().add(name, description, presolve)
