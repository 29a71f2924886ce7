// Named problem settings (key=value) with declared defaults, and typed, checked access.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "framework/setting_domain.h"

namespace lobatto {

struct SettingSpec {
  std::string name;
  std::string default_value;
  std::string description;
  // The values it may take, checked by check() before the problem is built (any text if omitted).
  SettingDomain domain = {};
};

class Settings {
 public:
  Settings() = default;
  Settings(std::vector<SettingSpec> specs) : specs_(std::move(specs)) {}

  // Throws InputError for a name not among the specs (listing them).
  void set(const std::string& name, const std::string& value);
  const std::string& text(const std::string& name) const;
  double number(const std::string& name) const;
  int integer(const std::string& name) const;
  bool flag(const std::string& name) const;
  // The effective value of every declared setting, defaults included.
  std::map<std::string, std::string> all() const;
  // Checks every effective value (defaults included) against its declared domain, then each
  // relation; throws InputError naming the first setting outside and its domain.
  void check(const std::vector<SettingRelation>& relations = {}) const;
  const std::vector<SettingSpec>& specs() const { return specs_; }

 private:
  std::vector<SettingSpec> specs_;
  std::map<std::string, std::string> values_;
};

}  // namespace lobatto
