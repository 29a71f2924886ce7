// A name -> factory table: each layer keeps its own (framework/problem_registry.h,
// transcriptions/transcription_registry.h, solvers/solver_registry.h, solvers/presolve_registry.h),
// and a plug-in adds itself from its own file with that layer's LOBATTO_REGISTER_* macro.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "framework/errors.h"

namespace lobatto {

template <class Factory>
class Registry {
 public:
  struct Entry {
    std::string name, description;
    Factory factory;
  };
  // Adding an existing name replaces the earlier entry.
  bool add(std::string name, std::string description, Factory f) {
    entries_[name] = Entry{name, std::move(description), std::move(f)};
    return true;
  }
  // Throws InputError "unknown KIND 'NAME'; valid: ..." for a name not registered.
  const Entry& get(const std::string& kind, const std::string& name) const;
  std::vector<const Entry*> list() const {
    std::vector<const Entry*> r;
    for (const auto& [n, e] : entries_) r.push_back(&e);
    return r;
  }

 private:
  std::map<std::string, Entry> entries_;
};

std::string join_names(const std::vector<std::string>& names);

template <class Factory>
const typename Registry<Factory>::Entry& Registry<Factory>::get(const std::string& kind,
                                                                const std::string& name) const {
  auto it = entries_.find(name);
  if (it != entries_.end()) return it->second;
  std::vector<std::string> valid;
  for (const auto& [n, e] : entries_) valid.push_back(n);
  throw InputError("unknown " + kind + " '" + name + "'; valid: " + join_names(valid));
}

}  // namespace lobatto

#define LOBATTO_CONCAT_(a, b) a##b
#define LOBATTO_CONCAT(a, b) LOBATTO_CONCAT_(a, b)
