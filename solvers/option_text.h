// Option values as text for NlpResult::options_in_force: numbers in the fewest digits that read
// back as the same double, so a recorded option repeats the solve exactly.
#pragma once

#include <charconv>
#include <string>

namespace lobatto {

inline std::string option_text(double v) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, v).ptr;
  return std::string(text, end);
}

}  // namespace lobatto
