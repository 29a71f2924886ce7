#!/usr/bin/env bash
# docs/cli.md must not drift from the helps: every option printed by `lobatto help`,
# `lobatto bench --help`, `lobatto plot --help`, `lobatto compare --help` or `lobatto sweep --help`
# (every token starting with --) appears in docs/cli.md, and every --option docs/cli.md mentions
# is printed by one of them.
#
# usage: test_cli_doc.sh LOBATTO DOCS_CLI_MD
set -u
LOBATTO=$1
DOC=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Options the parser accepts and docs/cli.md describes, but no help prints (reported; remove
# an entry once the help prints it). Each must still be accepted by `solve`, checked below.
accepted_not_in_help=(--verify)

options() { grep -oE -- '--[a-z][a-z0-9-]*' | sort -u; }

"$LOBATTO" help >"$work/help" 2>&1 || { echo "FAIL lobatto help exited $?"; exit 1; }
"$LOBATTO" bench --help >>"$work/help" 2>&1 || { echo "FAIL lobatto bench --help exited $?"; exit 1; }
"$LOBATTO" plot --help >>"$work/help" 2>&1 || { echo "FAIL lobatto plot --help exited $?"; exit 1; }
"$LOBATTO" compare --help >>"$work/help" 2>&1 || { echo "FAIL lobatto compare --help exited $?"; exit 1; }
"$LOBATTO" sweep --help >>"$work/help" 2>&1 || { echo "FAIL lobatto sweep --help exited $?"; exit 1; }
options <"$work/help" >"$work/printed"
options <"$DOC" >"$work/documented"
printf '%s\n' "${accepted_not_in_help[@]}" | sort -u >"$work/exempt"

failures=0
undocumented=$(comm -23 "$work/printed" "$work/documented")
if [ -n "$undocumented" ]; then
  echo "FAIL printed by the helps but not in $DOC:"; echo "$undocumented" | sed 's/^/  /'; failures=$((failures + 1))
fi
unprinted=$(comm -23 "$work/documented" "$work/printed" | comm -23 - "$work/exempt")
if [ -n "$unprinted" ]; then
  echo "FAIL in $DOC but printed by none of the helps (lobatto help, bench/plot/compare/sweep --help):"
  echo "$unprinted" | sed 's/^/  /'; failures=$((failures + 1))
fi
# The exemptions stay honest: each is a real solve option (parsing reaches the problem lookup).
for o in "${accepted_not_in_help[@]}"; do
  "$LOBATTO" solve no-such-problem "$o" --out "$work/x" >/dev/null 2>"$work/err"
  if grep -q "unknown option" "$work/err"; then
    echo "FAIL $o is exempted as accepted-but-not-in-help, but solve rejects it"; failures=$((failures + 1))
  elif grep -qxF -- "$o" "$work/printed"; then
    echo "FAIL $o is printed by the help now: remove it from accepted_not_in_help"; failures=$((failures + 1))
  fi
done

echo "$(wc -l <"$work/printed") options printed, $(wc -l <"$work/documented") documented, $failures failures"
[ "$failures" -eq 0 ]
