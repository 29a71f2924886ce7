// Running a writer of files (plots, a report) for a command: what it wrote listed on stdout, a
// failure of the tool behind it (gnuplot) exit 1 with the reason on stderr; bad input stays an
// InputError (exit 2, by the caller's handler).
#pragma once

#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "framework/errors.h"

namespace lobatto {

inline int list_written(const std::function<std::vector<std::string>()>& write,
                        const std::string& failure = "") {
  try {
    for (const auto& f : write()) std::printf("written        %s\n", f.c_str());
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "lobatto: %s%s\n", failure.c_str(), e.what());
    return 1;
  }
  return 0;
}

}  // namespace lobatto
