#!/usr/bin/env bash
# The core's function-size limits (.clang-tidy: 150 statements, cognitive complexity 40) on
# transcriptions/ (with internal/) and solvers/. Fails when a function not in scripts/tidy-exceptions.txt is over a
# limit, or when one listed there is no longer over it (take it off the list: the list only shrinks).
# usage: scripts/check-tidy.sh BUILD_DIR   (its compile_commands.json)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:?usage: check-tidy.sh BUILD_DIR}
if ! command -v clang-tidy >/dev/null; then
  echo "check-tidy: clang-tidy is not installed (scripts/install-deps.sh installs it)" >&2
  exit 1
fi
found=$(mktemp)
trap 'rm -f "$found"' EXIT
for f in "$root"/transcriptions/*.cpp "$root"/transcriptions/internal/*.cpp "$root"/solvers/*.cpp; do
  # (the build's GCC-only flags and -Werror are not clang-tidy's business: only its own checks count)
  { clang-tidy -p "$build" --quiet --extra-arg=-Wno-unknown-warning-option --extra-arg=-Wno-error "$f" 2>/dev/null || true; } |
    sed -n "s#^$root/\([^:]*\):[0-9]*:[0-9]*: warning: function '\([^']*\)' \(has cognitive complexity\|exceeds recommended size\).*#\1 \2 \3#p" |
    sed 's/has cognitive complexity/complexity/; s/exceeds recommended size/size/' >>"$found"
done
sort -u -o "$found" "$found"
expected=$({ grep -v '^#' "$root/scripts/tidy-exceptions.txt" || true; } | sed '/^$/d' | sort -u)
new=$(comm -23 "$found" <(printf '%s' "$expected" | sed '/^$/d'))
gone=$(comm -13 "$found" <(printf '%s' "$expected" | sed '/^$/d'))
status=0
if [ -n "$new" ]; then
  echo "check-tidy: over the limits of .clang-tidy (split the function):"; echo "$new" | sed 's/^/  /'; status=1
fi
if [ -n "$gone" ]; then
  echo "check-tidy: now within the limits; remove from scripts/tidy-exceptions.txt:"; echo "$gone" | sed 's/^/  /'; status=1
fi
[ $status -eq 0 ] && echo "check-tidy: $(wc -l <"$found") known exceptions, no new function over the limits"
exit $status
