#!/usr/bin/env bash
# Sets up a Debian 12 machine for addedmass and builds it.
#   scripts/dev.sh main   install what is missing, build (the Python package too, for
#                         Debian's /usr/bin/python3), regenerate the paper's Figs. 2-4
#                         from live runs (the quick preset, ~5 minutes on 2 cores)
#   scripts/dev.sh test   install what is missing, build, run every test (Release, then
#                         the pytest suite and the example notebooks, the unit tests again
#                         under AddressSanitizer + UBSan, with the fuzz corpora, and the
#                         threaded DEM tests under ThreadSanitizer): what CI runs
#   scripts/dev.sh fuzz   the same set-up, then each libFuzzer target for 12 s (clang), new
#                         inputs kept in build/fuzz: not in CI, whose 30 minutes it would
#                         pass; the corpora themselves run in every build's tests
#   scripts/dev.sh mutants the same set-up, then the mutation check (scripts/mutants.py):
#                         some 20 planted faults, each built and run against the unit tests
#                         without LAMMPS; every one must be caught (not in CI: ~1 hour)
set -euo pipefail
cd "$(dirname "$0")/.."
case "${1:-main}" in
  main | test | fuzz | mutants) ;;
  *)
    echo "usage: scripts/dev.sh main|test|fuzz|mutants" >&2
    exit 2
    ;;
esac

# What the build needs, then what only the Python package's users and tests need (installed
# in the background while the build runs: it is the larger download).
packages=(g++ cmake ninja-build pkg-config lammps
          libgsl-dev libeigen3-dev libboost-dev libgtest-dev libbenchmark-dev
          libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
          gnuplot-nox fonts-dejavu-core
          clang libomp-dev libclang-rt-dev
          help2man python3-dev pybind11-dev universal-ctags)
python_packages=(python3-numpy python3-pandas python3-pytest python3-nbclient python3-nbformat
                 python3-ipykernel python3-matplotlib)
sudo=""
[ "$(id -u)" -eq 0 ] || sudo=sudo
missing_of() {
  local p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || echo "$p"
  done
}
install() {
  echo "installing: $*"
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "$@"
}
mapfile -t missing < <(missing_of "${packages[@]}")
mapfile -t missing_python < <(missing_of "${python_packages[@]}")
if ((${#missing[@]} + ${#missing_python[@]})); then
  $sudo apt-get update -qq
fi
if ((${#missing[@]})); then
  install "${missing[@]}"
fi
python_install=""
if ((${#missing_python[@]})); then
  install "${missing_python[@]}" > /tmp/addedmass-apt-python.log 2>&1 &
  python_install=$!
fi
wait_for_python() {
  if [ -n "$python_install" ]; then
    wait "$python_install" || { cat /tmp/addedmass-apt-python.log >&2; exit 1; }
    python_install=""
  fi
}

jobs=$(nproc)
build() {
  cmake --preset "$1" >/dev/null
  cmake --build --preset "$1" -j "$jobs"
}

case "${1:-main}" in
  main)
    build release
    wait_for_python
    ./build/release/app/addedmass theory curve --out figures
    ./build/release/app/addedmass figure all --preset quick --out figures
    ;;
  test)
    build release
    wait_for_python
    ctest --preset release -j "$jobs"
    build asan
    ctest --preset asan -j "$jobs"
    build tsan
    ctest --preset tsan -j "$jobs"
    ;;
  fuzz)
    build fuzz
    wait_for_python
    ctest --preset fuzz -j "$jobs"
    ;;
  mutants)
    wait_for_python
    python3 scripts/mutants.py --jobs "$jobs"
    ;;
esac
