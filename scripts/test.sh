#!/usr/bin/env bash
# Runs all tests: installs missing packages, builds (Release) and runs ctest
# (GoogleTest for Core and Filters, Python tests of the wrapped module, the
# command-line tool, the demo's pictures, and the ParaView plugin in pvbatch,
# also under mpirun: ctest label "paraview").
#   scripts/test.sh [build-dir]        (default ./build)
# VTKCVT_WITH_PARAVIEW=0 leaves ParaView out (no install, no plugin, no
# "paraview" tests).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build}

VTKCVT_WITH_PARAVIEW=${VTKCVT_WITH_PARAVIEW:-1} "$root/scripts/build.sh" "$build"
cd "$build"
ctest --output-on-failure -j"$(nproc)"
