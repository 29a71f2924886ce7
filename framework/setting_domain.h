// The values a problem setting may take (a range, a sign, a list of words), declared beside the
// setting and checked before any work, and relations between settings (one below another).
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace lobatto {

class Settings;

class SettingDomain {
 public:
  enum class Ends { closed, open, open_lower, open_upper };

  // Any text: the problem reads it as it likes (the default).
  SettingDomain() = default;
  static SettingDomain number();  // any finite number
  static SettingDomain positive();
  static SettingDomain interval(double lower, double upper, Ends ends = Ends::closed);
  static SettingDomain above(double lower);     // (lower, inf)
  static SettingDomain at_least(double lower);  // [lower, inf)
  static SettingDomain integer(long lower, long upper);
  static SettingDomain one_of(std::vector<std::string> words);
  static SettingDomain boolean();  // true/false, yes/no, 1/0, on/off

  // Why the domain is what it is, printed after it: "(the constrained-arc regime)".
  SettingDomain& because(std::string reason);
  // The domain as printed, when a number would read worse: "(0, 1/6]" instead of "(0, 0.1666666667]".
  SettingDomain& shown_as(std::string text);

  // "a number in (0, 1/6] (the constrained-arc regime)", "one of paper, consistent", "any text".
  std::string describe() const;
  // Throws InputError "setting 'NAME' must be DESCRIPTION, got VALUE" when `value` is outside.
  void check(const std::string& name, const std::string& value) const;

 private:
  enum class Kind { text, number, integer, words, flag };
  Kind kind_ = Kind::text;
  double lower_ = -std::numeric_limits<double>::infinity();
  double upper_ = std::numeric_limits<double>::infinity();
  Ends ends_ = Ends::closed;
  std::vector<std::string> words_;
  std::string reason_, shown_;
  std::string range_text() const;
};

// A condition on several settings together (switch_radius > final_radius), checked after each
// setting's own domain.
struct SettingRelation {
  std::string statement;           // "switch_radius must exceed final_radius"
  std::vector<std::string> names;  // the settings it reads, printed with their values on failure
  std::function<bool(const Settings&)> holds;
};

}  // namespace lobatto
