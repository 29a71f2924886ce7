#!/usr/bin/env bash
# Each file here is a problem with one wrong callback; its first line names the message expected.
# The compiler must fail with that message as its one and only error, in a few lines (before the
# static_asserts, 115-693 lines followed, repeated for every dual-number width).
# usage: check.sh CXX SOURCE_DIR
set -u
CXX=$1
SOURCE=$2
failures=0
for f in "$SOURCE"/tests/compile_errors/*.cpp; do
  expect=$(sed -n '1s|^// expect: ||p' "$f")
  log=$(mktemp)
  if "$CXX" -std=c++20 -I"$SOURCE" -I/usr/include/eigen3 -fsyntax-only "$f" >"$log" 2>&1; then
    echo "FAIL $(basename "$f"): compiled"; failures=$((failures + 1))
  elif [ "$(grep -c 'error:' "$log")" -ne 1 ] || ! grep -qF "error: static assertion failed: $expect" "$log"; then
    echo "FAIL $(basename "$f"): expected the one error '$expect', got:"; grep 'error:' "$log" | head -5
    failures=$((failures + 1))
  elif [ "$(wc -l <"$log")" -gt 20 ]; then
    echo "FAIL $(basename "$f"): $(wc -l <"$log") lines of diagnostics"; failures=$((failures + 1))
  else
    echo "ok   $(basename "$f"): $(wc -l <"$log") lines"
  fi
  rm -f "$log"
done
[ "$failures" -eq 0 ]
