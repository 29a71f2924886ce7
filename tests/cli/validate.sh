# Sourced by the CLI tests: validate SOLUTION.json [--problem NAME] with the repository's own check
# ($VALIDATE, tests/tools/check_solution.py) and, where it exists, ../shared's ($SHARED).
validate() {
  python3 "$VALIDATE" "$@" || return 1
  if [ -n "$SHARED" ] && [ -f "$SHARED" ]; then python3 "$SHARED" "$@" || return 1; fi
}
if [ -n "$SHARED" ] && [ ! -f "$SHARED" ]; then
  echo "note: $SHARED is absent; solutions are checked by $VALIDATE alone"
fi
