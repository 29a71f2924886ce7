# Sourced by the CLI tests: validate SOLUTION.json [--problem NAME] with the repository's own check
# ($VALIDATE, tests/tools/check_solution.py) and, where it exists, ../shared's ($SHARED).
# ../shared's validator was written for "lobatto-solution/1" and names any other format as a
# defect; every other field it checks must still pass, so its format line alone is accepted.
validate() {
  python3 "$VALIDATE" "$@" || return 1
  if [ -n "$SHARED" ] && [ -f "$SHARED" ]; then
    local out
    if ! out=$(python3 "$SHARED" "$@"); then
      if printf '%s\n' "$out" | grep -vqx "format is 'lobatto-solution/2', expected 'lobatto-solution/1'"; then
        printf '%s\n' "$out"
        return 1
      fi
    fi
  fi
}
if [ -n "$SHARED" ] && [ ! -f "$SHARED" ]; then
  echo "note: $SHARED is absent; solutions are checked by $VALIDATE alone"
fi
