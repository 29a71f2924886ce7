#!/usr/bin/env bash
# The installed package, as a user outside the tree sees it: `cmake --install` the (already
# built) build tree into a temporary prefix, check the installed `lobatto` runs from there, then
# configure and build docs/examples/double_integrator, as installed in PREFIX/share/lobatto/examples,
# against that prefix alone (find_package(lobatto CONFIG REQUIRED)), list its problem and solve it,
# and compare the optimum in solution.json with the closed form J* = L/vmax + (4 sqrt 2/3) vmax, T* = L/vmax + (2 sqrt 2/3) vmax.
#
# usage: test_install_and_example.sh CMAKE BUILD_DIR SOURCE_DIR CXX_COMPILER [LAUNCHER]
# LOBATTO_BUILD_LOCK=FILE (optional) serialises the example's build with flock on FILE.
set -u
CMAKE=$1
BUILD=$2
SOURCE=$3
CXX=$4
LAUNCHER=${5:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
passes=0
fail() { echo "FAIL $1"; [ -f "$work/log" ] && tail -40 "$work/log"; failures=$((failures + 1)); }
pass() { passes=$((passes + 1)); }
locked() { if [ -n "${LOBATTO_BUILD_LOCK:-}" ]; then flock "$LOBATTO_BUILD_LOCK" "$@"; else "$@"; fi; }

# docs/tutorial.md shows the example's files complete: each listing must be the file itself.
python3 - "$SOURCE/docs/tutorial.md" "$SOURCE/docs/examples/double_integrator" >"$work/log" 2>&1 <<'PY'
import re, sys
text, folder = open(sys.argv[1]).read(), sys.argv[2]
listings = re.findall(r"<!-- listing: (\S+) -->\n```[a-z]*\n(.*?)```", text, re.S)
names = sorted(n for n, _ in listings)
bad = [n for n, body in listings if open(f"{folder}/{n}").read() != body]
if names != ["CMakeLists.txt", "double_integrator.cpp", "main.cpp"] or bad:
    sys.exit(f"tutorial listings {names}; differing from the files: {bad}")
PY
[ $? -eq 0 ] && pass || fail "docs/tutorial.md listings differ from docs/examples/double_integrator"

prefix=$work/prefix
if "$CMAKE" --install "$BUILD" --prefix "$prefix" >"$work/log" 2>&1; then pass; else fail "cmake --install"; fi
for f in include/lobatto/framework/registry.h include/lobatto/apps/cli.h include/lobatto/solvers/solver.h \
         include/lobatto/transcriptions/transcription.h include/lobatto/problems/lunar_transfer/lunar_model.h \
         lib/liblobatto.so bin/lobatto lib/cmake/lobatto/lobattoConfig.cmake \
         lib/cmake/lobatto/lobattoConfigVersion.cmake lib/cmake/lobatto/lobattoTargets.cmake; do
  [ -e "$prefix/$f" ] && pass || fail "not installed: $f"
done
# The installed executable finds the installed library through its RPATH ($ORIGIN/../lib).
if env -u LD_LIBRARY_PATH "$prefix/bin/lobatto" list >"$work/log" 2>&1 && grep -q orbit-raising "$work/log"; then
  pass; else fail "installed lobatto list"; fi
ldd "$prefix/bin/lobatto" | grep -F "$prefix/bin/../lib/liblobatto.so" >/dev/null && pass ||
  { ldd "$prefix/bin/lobatto" >"$work/log"; fail "installed lobatto does not load the installed liblobatto.so"; }

# The Python package: where Debian's python3 looks for a prefix's packages, its extension finding
# the installed library through its RPATH (not the build tree: no PYTHONPATH, no LD_LIBRARY_PATH).
pydir=$(ls -d "$prefix"/lib/python3*/dist-packages 2>/dev/null | head -1)
if [ -n "$pydir" ] && [ -e "$pydir/lobatto/__init__.py" ] && ls "$pydir"/lobatto/_lobatto*.so >/dev/null 2>&1; then
  pass; else fail "the Python package is not installed under $prefix/lib/python3*/dist-packages"; fi
if (cd "$work" && env -u LD_LIBRARY_PATH PYTHONPATH="$pydir" /usr/bin/python3 -c "
import lobatto as lo
assert lo.__file__.startswith('$pydir'), lo.__file__
s = lo.solve('brachistochrone', quiet=True)
assert s.converged and abs(s.objective - 1.8016) < 1e-3, s.objective
" >"$work/log" 2>&1) && ldd "$pydir"/lobatto/_lobatto*.so | grep -qF "$prefix/"; then
  pass; else cat "$work/log"; ldd "$pydir"/lobatto/_lobatto*.so; fail "the installed Python package does not solve with the installed library"; fi

# The examples are installed beside the package (share/lobatto/examples), the tutorial's and
# docs/multi-phase.md's each a CMake project of its own, with the built-in problems' sources.
examples=$prefix/share/lobatto/examples
for f in double_integrator/CMakeLists.txt double_integrator/double_integrator.cpp burn_coast_burn/CMakeLists.txt \
         burn_coast_burn/burn_coast_burn.cpp burn_coast_burn/main.cpp problems/orbit_raising/orbit_raising.cpp \
         problems/lunar_transfer/lunar_transfer.cpp python/orbit_raising_two_phase.py; do
  [ -e "$examples/$f" ] && pass || fail "not installed: share/lobatto/examples/$f"
done

# The installed example, configured against the prefix only.
ex=$work/example
launcher_args=()
[ -n "$LAUNCHER" ] && launcher_args=(-DCMAKE_CXX_COMPILER_LAUNCHER="$LAUNCHER")
if "$CMAKE" -S "$examples/double_integrator" -B "$ex" -DCMAKE_BUILD_TYPE=Release \
     -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_CXX_COMPILER="$CXX" "${launcher_args[@]}" >"$work/log" 2>&1; then
  pass; else fail "configure the example"; fi
grep -i "warning" "$work/log" && fail "warnings configuring the example" || pass
if locked "$CMAKE" --build "$ex" -j2 >"$work/log" 2>&1; then pass; else fail "build the example"; fi
example=$ex/double_integrator

# Every installed header compiles on its own against the prefix: a public header includes only
# public headers (docs/architecture.md), and nothing internal is installed by mistake.
hd=$work/headers
mkdir -p "$hd/src"
: >"$hd/sources"
(cd "$prefix/include/lobatto" && find . -name '*.h' | sed 's|^\./||' | sort) >"$work/installed-headers"
while read -r h; do
  f="$hd/src/$(echo "$h" | tr '/.' '__').cpp"
  echo "#include \"$h\"" >"$f"
  echo "  $f" >>"$hd/sources"
done <"$work/installed-headers"
{ echo 'cmake_minimum_required(VERSION 3.25)'; echo 'project(headers LANGUAGES CXX)'
  echo 'find_package(lobatto CONFIG REQUIRED)'; echo 'add_library(headers OBJECT'; cat "$hd/sources"; echo ')'
  echo 'target_link_libraries(headers PRIVATE lobatto::lobatto)'; } >"$hd/CMakeLists.txt"
if "$CMAKE" -S "$hd" -B "$hd/build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_CXX_COMPILER="$CXX" \
     "${launcher_args[@]}" >"$work/log" 2>&1 && locked "$CMAKE" --build "$hd/build" -j2 >"$work/log" 2>&1; then
  pass; else cat "$work/log" | grep -m5 -i error; fail "an installed header does not compile on its own"; fi
grep -q "transcriptions/collocation_nlp.h\|solvers/ipopt_solver.h\|apps/sweep_plan.h" "$work/installed-headers" &&
  fail "internal headers are installed" || pass

if "$example" list >"$work/log" 2>&1 && grep -q "^  double-integrator " "$work/log" &&
   grep -q "^  orbit-raising " "$work/log"; then pass; else fail "example list lacks double-integrator or the built-in problems"; fi

check_optimum() {  # out_dir
  python3 - "$1/solution.json" <<'PY'
import json, math, sys
j = json.load(open(sys.argv[1]))
L, vmax = float(j["settings"]["distance"]), float(j["settings"]["vmax"])
J = L / vmax + 4 * math.sqrt(2) / 3 * vmax
T = L / vmax + 2 * math.sqrt(2) / 3 * vmax
got_J, got_T = j["objective"], j["phases"][0]["time"][-1]
ok = j["status"] == "optimal" and abs(got_J - J) <= 1e-4 * J and abs(got_T - T) <= 1e-4 * T
print(f"L={L} vmax={vmax}: J {got_J:.9g} vs {J:.9g} (rel {abs(got_J - J) / J:.1e}), "
      f"T {got_T:.9g} vs {T:.9g} (rel {abs(got_T - T) / T:.1e}), status {j['status']}")
sys.exit(0 if ok else 1)
PY
}

out=$work/out
if "$example" solve double-integrator --quiet --out "$out" >"$work/log" 2>&1; then pass; else fail "example solve"; fi
if check_optimum "$out" >"$work/log" 2>&1; then pass; cat "$work/log"; else fail "optimum"; fi
out2=$work/out2
if "$example" solve double-integrator --set distance=6 --set vmax=1.5 --transcription gauss-lobatto-7 \
     --quiet --out "$out2" >"$work/log" 2>&1; then pass; else fail "example solve with settings"; fi
if check_optimum "$out2" >"$work/log" 2>&1; then pass; cat "$work/log"; else fail "optimum with settings"; fi
"$example" solve double-integrator --set distance=1 --out "$work/bad" >"$work/log" 2>&1
[ $? -eq 2 ] && grep -q "settings: distance must be at least" "$work/log" && [ ! -e "$work/bad" ] && pass ||
  fail "bad setting not refused"

echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
