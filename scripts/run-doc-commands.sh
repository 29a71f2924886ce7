#!/usr/bin/env bash
# Runs every `build/lobatto …` command shown in a code block of README.md and docs/*.md, in
# document order, in a scratch folder (so no committed file is touched), and checks each exit
# code: 0, or the N of a trailing "# exit N" comment. The tutorial's cmake/install commands are
# run by tests/install/test_install_and_example.sh instead.
#   usage: scripts/run-doc-commands.sh [BUILD_DIR]      (after `make build`; a few minutes)
set -u
repo=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$repo/build}" && pwd)
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
ln -s "$build" "$scratch/build"
ln -s "$repo/python" "$scratch/python"  # the problem files of docs/python.md
mkdir -p "$scratch/docs"
commands=$(python3 - "$repo" <<'PY'
import glob, os, re, sys
repo = sys.argv[1]
for path in [os.path.join(repo, "README.md")] + sorted(glob.glob(os.path.join(repo, "docs", "*.md"))):
    inside, pending = False, ""
    for line in open(path):
        if line.strip().startswith("```"):
            inside = not inside
            continue
        if not inside:
            continue
        text = pending + line.rstrip("\n")
        if text.endswith("\\"):
            pending = text[:-1] + " "
            continue
        pending = ""
        text = text.strip()
        if text.startswith("build/lobatto "):
            want = re.search(r"#\s*exit\s+(\d+)", text)
            cmd = re.sub(r"\s+#.*$", "", text)
            print("%s\t%s\t%s" % (want.group(1) if want else "0", os.path.relpath(path, repo), cmd))
PY
)
pass=0
fail=0
while IFS=$'\t' read -r want where cmd; do
  [ -z "$cmd" ] && continue
  start=$(date +%s)
  (cd "$scratch" && eval "$cmd" >"$scratch/last.out" 2>"$scratch/last.err")
  got=$?
  if [ "$got" -eq "$want" ]; then
    pass=$((pass + 1))
    echo "ok   ($(( $(date +%s) - start )) s) $where: $cmd"
  else
    fail=$((fail + 1))
    echo "FAIL exit $got, expected $want: $where: $cmd"
    tail -5 "$scratch/last.err"
  fi
done <<<"$commands"
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
