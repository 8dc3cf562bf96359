#!/usr/bin/env bash
# Installs the Debian 12 packages Jettison builds, tests and benchmarks with (as root, or via
# sudo). Does nothing when they are all there already.
set -euo pipefail
PACKAGES=(
  build-essential cmake pkg-config
  libhdf5-dev libyaml-dev libudunits2-dev libqhull-dev libnlopt-dev
  liblapacke-dev libopenblas-dev libcairo2-dev
  libassimp-dev  # clearance: mesh import (STL, OBJ, PLY, glTF ...)
  libsqlite3-dev zlib1g-dev libopenmpi-dev openmpi-bin  # envelope: run database, MPI ranks
  libcmocka-dev python3 python3-numpy python3-scipy python3-h5py valgrind  # tests: cmocka, SciPy, h5py, memcheck
  g++ libfcl-dev  # tests and bench only: the FCL cross-check (C++), never linked into libjettison
  openfoam  # jettison cfd runs it; its test runs a real case (~66 MB download)
  openfoam-examples  # tests: OpenFOAM's airFoil2D tutorial as a template (~36 MB)
  clang libclang-rt-14-dev libomp-14-dev llvm-14 clang-tidy cppcheck  # analysis, fuzzing: tools/analyse.sh, tools/fuzz.sh
  libjs-three  # jettison report: three.js r111, copied into each report for its 3D view
  chromium chromium-driver python3-selenium  # tests: the report opened in a real browser
)
# Node.js runs the Khronos glTF validator in the tests of jettison view; a node and npm of
# another origin (nodesource, nvm) on the PATH are used as they are.
command -v node >/dev/null 2>&1 || PACKAGES+=(nodejs)
command -v npm >/dev/null 2>&1 || PACKAGES+=(npm)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update
  $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi
# The glTF validator at the version package-lock.json pins (tests/output/test_gltf.c), into
# tools/gltf-validator/node_modules; once, unless the lock file changed since.
validator="$(dirname "$0")/gltf-validator"
if [ ! -f "$validator/node_modules/.package-lock.json" ] ||
   [ "$validator/package-lock.json" -nt "$validator/node_modules/.package-lock.json" ]; then
  npm ci --prefix "$validator" --no-audit --no-fund ||
    echo "warning: npm ci failed: the glTF validation test (output.test_gltf) will skip" >&2
fi
