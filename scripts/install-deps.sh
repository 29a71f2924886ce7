#!/usr/bin/env bash
# Installs the Debian packages lobatto needs to build, test and plot (and MPI, for `mpirun lobatto sweep`;
# optional to CMake, which builds without it when it is missing; and Chromium, which the ctest
# `report` opens the HTML reports in, checking the screenshots with python3-pil). Idempotent: it checks
# each package first and runs apt-get only when something is missing. libopenblas0-serial becomes the
# system's BLAS and LAPACK (Debian's alternatives), which MUMPS factorises with (docs/solvers.md,
# "The BLAS").
set -euo pipefail

packages=(
  build-essential cmake pkg-config ccache clang-format clang-tidy
  libeigen3-dev
  coinor-libipopt-dev
  libopenblas0-serial
  libnlopt-cxx-dev
  libceres-dev
  libboost-dev
  nlohmann-json3-dev
  libgtest-dev libgmock-dev
  libbenchmark-dev
  python3 python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib
  gnuplot-nox
  chromium python3-pil
  libopenmpi-dev openmpi-bin
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
