// Named problem settings (key=value) with declared defaults, and typed, checked access.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace lobatto {

struct SettingSpec {
  std::string name;
  std::string default_value;
  std::string description;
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
  const std::vector<SettingSpec>& specs() const { return specs_; }

 private:
  std::vector<SettingSpec> specs_;
  std::map<std::string, std::string> values_;
};

}  // namespace lobatto
