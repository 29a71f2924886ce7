// Checks of the invariants the collocation NLP's assembly relies on (which entries a pass assigns
// rather than adds, how its runs are numbered, the kernels' depth limits). On in debug builds and
// in the sanitizer build (LOBATTO_CHECK_INVARIANTS), compiled out otherwise. A failed check throws
// std::logic_error naming it. Internal to transcriptions/.
#pragma once

#include <stdexcept>
#include <string>

#if !defined(NDEBUG) || defined(LOBATTO_CHECK_INVARIANTS)
#define LOBATTO_INVARIANT(condition, what)                                                       \
  do {                                                                                           \
    if (!(condition))                                                                            \
      throw std::logic_error(std::string("collocation NLP invariant broken: ") + (what) + " (" + \
                             #condition + ")");                                                  \
  } while (false)
#else
// (Unevaluated, so that what the check alone uses still counts as used.)
#define LOBATTO_INVARIANT(condition, what) static_cast<void>(sizeof(condition))
#endif
