// The two kinds of failure a user sees: bad input (exit code 2) and a failed computation.
#pragma once

#include <stdexcept>
#include <string>

namespace lobatto {

// Something the user asked for is wrong; the message says what, and what is valid.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace lobatto
