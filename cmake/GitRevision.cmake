# Run at every build (cmake -P, from the lobatto_git_revision target of CMakeLists.txt): writes
# OUTPUT, a header with the commit and dirtiness of the checkout SOURCE_DIR, only when they
# changed, so that a rebuild at the same commit compiles nothing. Without git (GIT unset or not
# found) or outside a repository (a release tarball) the commit is "unknown".
#
#   cmake -DSOURCE_DIR=... -DOUTPUT=.../lobatto_git_revision.h [-DGIT=/usr/bin/git] -P GitRevision.cmake
set(commit "unknown")
set(dirty "false")
if(GIT)
  # The checkout must be SOURCE_DIR's own: a tarball unpacked inside another repository (a
  # packaging one) is not built from that repository's commit.
  execute_process(COMMAND "${GIT}" -C "${SOURCE_DIR}" rev-parse --show-toplevel
                  OUTPUT_VARIABLE top RESULT_VARIABLE failed ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
  file(REAL_PATH "${SOURCE_DIR}" source)
  if(NOT failed)
    file(REAL_PATH "${top}" top)
  endif()
  if(NOT failed AND top STREQUAL source)
    execute_process(COMMAND "${GIT}" -C "${SOURCE_DIR}" rev-parse --verify HEAD
                    OUTPUT_VARIABLE head RESULT_VARIABLE failed ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
  else()
    set(failed 1)
  endif()
  if(NOT failed AND head MATCHES "^[0-9a-f]+$")
    set(commit "${head}")
    # Tracked files only (a build folder or a scratch file beside them is no change to the code);
    # --no-optional-locks: no index refresh written, which could collide with the user's own git.
    execute_process(COMMAND "${GIT}" --no-optional-locks -C "${SOURCE_DIR}" status --porcelain
                            --untracked-files=no
                    OUTPUT_VARIABLE changes RESULT_VARIABLE failed ERROR_QUIET)
    if(NOT failed AND NOT changes STREQUAL "")
      set(dirty "true")
    endif()
  endif()
endif()
set(text "// Written by cmake/GitRevision.cmake at build time; do not edit.
#define LOBATTO_GIT_COMMIT \"${commit}\"
#define LOBATTO_GIT_DIRTY ${dirty}
")
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" old)
else()
  set(old "")
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUTPUT}" "${text}")
endif()
