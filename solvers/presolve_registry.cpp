#include "solvers/presolve_registry.h"

namespace lobatto {

Registry<Presolve>& presolve_registry() {
  static Registry<Presolve> r;
  return r;
}

const Presolve& find_presolve(const std::string& name) {
  return presolve_registry().get("presolve", name).factory;
}

}  // namespace lobatto
