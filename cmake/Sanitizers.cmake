# LOBATTO_SANITIZE=ON: AddressSanitizer and UndefinedBehaviorSanitizer on everything built here
# (the library, the command line, the tests). Any undefined behaviour aborts (no recovery).
# Debian's Ipopt, MUMPS, Ceres and NLopt are not instrumented: tests/sanitizers/lsan.supp
# silences the leak reports from inside them (tests/CMakeLists.txt sets the environment).
option(LOBATTO_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(LOBATTO_SANITIZE)
  set(LOBATTO_SANITIZE_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer
                             -fno-sanitize-recover=undefined)
  add_compile_options(${LOBATTO_SANITIZE_FLAGS})
  # The collocation NLP's invariant checks (transcriptions/internal/invariants.h), as in Debug.
  add_compile_definitions(LOBATTO_CHECK_INVARIANTS)
  add_link_options(${LOBATTO_SANITIZE_FLAGS})
  # For ctest (every test) and the test discovery at build time.
  set(LOBATTO_SANITIZE_ENV
      "ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1"
      "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/tests/sanitizers/lsan.supp:print_suppressions=0"
      "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endif()
