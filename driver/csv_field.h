// One field of a CSV table as RFC 4180 has it: quoted when it holds a comma, a quote or a line
// break, its quotes doubled. (Ipopt's algorithm in the bench table, "interior point, exact
// Hessian", shifted every later column by one before it was quoted.)
#pragma once

#include <string>

namespace lobatto {

inline std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string r = "\"";
  for (char c : s) r += c == '"' ? std::string("\"\"") : std::string(1, c);
  return r + "\"";
}

}  // namespace lobatto
