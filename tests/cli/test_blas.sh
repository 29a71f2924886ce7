#!/bin/sh
# MUMPS runs on the system's BLAS (libblas.so.3 or liblapack.so.3, as Debian's alternatives choose;
# docs/solvers.md, "The BLAS"): liblobatto does not depend on ATLAS's own libf77blas or libatlas,
# which as its direct dependencies came first in the symbol lookup and took MUMPS's dgemm_.
# usage: test_blas.sh LOBATTO LIBLOBATTO
set -eu
lobatto=$1
lib=$2
if readelf -d "$lib" | grep -E 'NEEDED.*(libf77blas|libatlas)'; then
  echo "FAIL: $lib depends on ATLAS's own BLAS"
  exit 1
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
LD_BIND_NOW=1 LD_DEBUG=bindings LD_DEBUG_OUTPUT="$out/ld" \
  "$lobatto" solve brachistochrone --segments 4 --quiet --no-verify --out "$out/s" >/dev/null 2>&1
binding=$(cat "$out"/ld.* | grep -m1 "libdmumps[^ ]* .* normal symbol \`dgemm_'" || true)
case "$binding" in
  "") echo "FAIL: no binding of MUMPS's dgemm_ was reported"; exit 1 ;;
  *"/libblas.so.3 "*|*"/liblapack.so.3 "*) echo "ok: $binding" ;;
  *) echo "FAIL: MUMPS's dgemm_ is not the system's BLAS: $binding"; exit 1 ;;
esac
