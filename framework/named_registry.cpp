#include "framework/named_registry.h"

namespace lobatto {

std::string join_names(const std::vector<std::string>& names) {
  std::string r;
  for (const auto& n : names) r += (r.empty() ? "" : ", ") + n;
  return r;
}

}  // namespace lobatto
