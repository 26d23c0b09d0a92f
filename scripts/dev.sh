#!/usr/bin/env bash
# Sets up a Debian 12 machine for addedmass and builds it.
#   scripts/dev.sh main   install what is missing, build (the Python package too, for
#                         Debian's /usr/bin/python3), regenerate the paper's Figs. 2-4
#                         from live runs (the quick preset, ~5 minutes on 2 cores)
#   scripts/dev.sh test   install what is missing, build, run every test (Release, then
#                         the pytest suite and the example notebooks, the unit tests again
#                         under AddressSanitizer + UBSan, the threaded DEM tests under
#                         ThreadSanitizer, and each fuzz target for 20 s)
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(g++ cmake ninja-build pkg-config lammps
          libgsl-dev libeigen3-dev libboost-dev libgtest-dev libbenchmark-dev
          libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
          gnuplot-nox fonts-dejavu-core
          clang libomp-dev libclang-rt-dev
          help2man python3-dev pybind11-dev python3-numpy python3-pandas python3-pytest
          python3-nbclient python3-nbformat python3-ipykernel python3-matplotlib jupyter-nbconvert)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  echo "installing: ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

jobs=$(nproc)
build() {
  cmake --preset "$1" >/dev/null
  cmake --build --preset "$1" -j "$jobs"
}

case "${1:-main}" in
  main)
    build release
    ./build/release/app/addedmass theory curve --out figures
    ./build/release/app/addedmass figure all --preset quick --out figures
    ;;
  test)
    build release
    ctest --preset release -j "$jobs"
    build asan
    ctest --preset asan -j "$jobs"
    build tsan
    ctest --preset tsan -j "$jobs"
    build fuzz
    ctest --preset fuzz -j "$jobs"
    ;;
  *)
    echo "usage: scripts/dev.sh main|test" >&2
    exit 2
    ;;
esac
