#include "framework/setting_domain.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "framework/errors.h"

namespace lobatto {

namespace {
std::string number_text(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

bool parse_number(const std::string& text, double& v) {
  std::istringstream in(text);
  return (in >> v) && (in >> std::ws).eof() && std::isfinite(v);
}

bool parse_integer(const std::string& text, long& v) {
  std::istringstream in(text);
  return (in >> v) && (in >> std::ws).eof();
}
}  // namespace

SettingDomain SettingDomain::number() {
  SettingDomain d;
  d.kind_ = Kind::number;
  return d;
}

SettingDomain SettingDomain::positive() { return above(0.0); }

SettingDomain SettingDomain::interval(double lower, double upper, Ends ends) {
  SettingDomain d = number();
  d.lower_ = lower;
  d.upper_ = upper;
  d.ends_ = ends;
  return d;
}

SettingDomain SettingDomain::above(double lower) {
  return interval(lower, std::numeric_limits<double>::infinity(), Ends::open);
}

SettingDomain SettingDomain::at_least(double lower) {
  return interval(lower, std::numeric_limits<double>::infinity(), Ends::open_upper);
}

SettingDomain SettingDomain::integer(long lower, long upper) {
  SettingDomain d = interval(static_cast<double>(lower), static_cast<double>(upper));
  d.kind_ = Kind::integer;
  return d;
}

SettingDomain SettingDomain::one_of(std::vector<std::string> words) {
  SettingDomain d;
  d.kind_ = Kind::words;
  d.words_ = std::move(words);
  return d;
}

SettingDomain SettingDomain::boolean() {
  SettingDomain d;
  d.kind_ = Kind::flag;
  return d;
}

SettingDomain& SettingDomain::because(std::string reason) {
  reason_ = std::move(reason);
  return *this;
}

SettingDomain& SettingDomain::shown_as(std::string text) {
  shown_ = std::move(text);
  return *this;
}

std::string SettingDomain::range_text() const {
  if (!shown_.empty()) return shown_;
  const bool open_lo = ends_ == Ends::open || ends_ == Ends::open_lower || std::isinf(lower_);
  const bool open_up = ends_ == Ends::open || ends_ == Ends::open_upper || std::isinf(upper_);
  std::string r(open_lo ? "(" : "[");
  r += number_text(lower_);
  r += ", ";
  r += number_text(upper_);
  r += open_up ? ")" : "]";
  return r;
}

std::string SettingDomain::describe() const {
  std::string d;
  switch (kind_) {
    case Kind::text:
      d = "any text";
      break;
    case Kind::flag:
      d = "true or false";
      break;
    case Kind::words:
      for (const auto& w : words_) d += (d.empty() ? "one of " : ", ") + w;
      break;
    case Kind::number:
    case Kind::integer: {
      if (std::isinf(lower_) && std::isinf(upper_) && shown_.empty())
        d = kind_ == Kind::integer ? "an integer" : "a finite number";
      else if (kind_ == Kind::number && lower_ == 0 && std::isinf(upper_) && ends_ == Ends::open &&
               shown_.empty())
        d = "positive";
      else if (kind_ == Kind::number && std::isinf(upper_) && shown_.empty())
        d = (ends_ == Ends::open || ends_ == Ends::open_lower ? "above " : "at least ") + number_text(lower_);
      else
        d = (kind_ == Kind::integer ? "an integer in " : "in ") + range_text();
      break;
    }
  }
  if (!reason_.empty()) d += " (" + reason_ + ")";
  return d;
}

void SettingDomain::check(const std::string& name, const std::string& value) const {
  bool ok = true;
  std::string got = value;
  switch (kind_) {
    case Kind::text:
      return;
    case Kind::flag:
      ok = value == "true" || value == "false" || value == "yes" || value == "no" || value == "1" ||
           value == "0" || value == "on" || value == "off";
      got = "'" + value + "'";
      break;
    case Kind::words:
      ok = false;
      for (const auto& w : words_) ok = ok || w == value;
      got = "'" + value + "'";
      break;
    case Kind::integer: {
      long v = 0;
      if (!parse_integer(value, v))
        throw InputError("setting '" + name + "' must be an integer, got '" + value + "'");
      ok = v >= lower_ && v <= upper_;
      break;
    }
    case Kind::number: {
      double v = 0;
      if (!parse_number(value, v))
        throw InputError("setting '" + name + "' must be a finite number, got '" + value + "'");
      const bool open_lo = ends_ == Ends::open || ends_ == Ends::open_lower;
      const bool open_up = ends_ == Ends::open || ends_ == Ends::open_upper;
      ok = (open_lo ? v > lower_ : v >= lower_) && (open_up ? v < upper_ : v <= upper_);
      break;
    }
  }
  if (!ok) throw InputError("setting '" + name + "' must be " + describe() + ", got " + got);
}

}  // namespace lobatto
