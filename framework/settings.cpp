#include "framework/settings.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "framework/errors.h"

namespace lobatto {

namespace {
std::string names(const std::vector<SettingSpec>& specs) {
  std::string r;
  for (const auto& s : specs) r += (r.empty() ? "" : ", ") + s.name;
  return r.empty() ? "(none)" : r;
}
}  // namespace

void Settings::set(const std::string& name, const std::string& value) {
  for (const auto& s : specs_)
    if (s.name == name) {
      values_[name] = value;
      return;
    }
  throw InputError("unknown setting '" + name + "'; valid settings: " + names(specs_));
}

const std::string& Settings::text(const std::string& name) const {
  auto it = values_.find(name);
  if (it != values_.end()) return it->second;
  for (const auto& s : specs_)
    if (s.name == name) return s.default_value;
  throw InputError("unknown setting '" + name + "'; valid settings: " + names(specs_));
}

double Settings::number(const std::string& name) const {
  const std::string& v = text(name);
  std::istringstream in(v);
  double d;
  if (!(in >> d) || !(in >> std::ws).eof() || !std::isfinite(d))
    throw InputError("setting '" + name + "' must be a finite number, got '" + v + "'");
  return d;
}

int Settings::integer(const std::string& name) const {
  const std::string& v = text(name);
  std::istringstream in(v);
  long d;
  if (!(in >> d) || !(in >> std::ws).eof() || d < std::numeric_limits<int>::min() ||
      d > std::numeric_limits<int>::max())
    throw InputError("setting '" + name + "' must be an integer (at most " +
                     std::to_string(std::numeric_limits<int>::max()) + " in magnitude), got '" + v + "'");
  return static_cast<int>(d);
}

bool Settings::flag(const std::string& name) const {
  const std::string& v = text(name);
  if (v == "true" || v == "yes" || v == "1" || v == "on") return true;
  if (v == "false" || v == "no" || v == "0" || v == "off") return false;
  throw InputError("setting '" + name + "' must be true or false, got '" + v + "'");
}

void Settings::check(const std::vector<SettingRelation>& relations) const {
  for (const auto& s : specs_) s.domain.check(s.name, text(s.name));
  for (const auto& r : relations) {
    if (r.holds(*this)) continue;
    std::string values;
    for (const auto& n : r.names) values += (values.empty() ? "" : ", ") + n + "=" + text(n);
    throw InputError("settings: " + r.statement + (values.empty() ? "" : ", got " + values));
  }
}

std::map<std::string, std::string> Settings::all() const {
  std::map<std::string, std::string> r;
  for (const auto& s : specs_) r[s.name] = text(s.name);
  return r;
}

}  // namespace lobatto
