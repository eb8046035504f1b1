#!/usr/bin/env bash
# Runs all tests: installs missing packages, builds (Release) and runs ctest
# (GoogleTest for Core and Filters, Python tests of the wrapped module).
#   scripts/test.sh [build-dir]        (default ./build)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build}

"$root/scripts/build.sh" "$build"
cd "$build"
ctest --output-on-failure -j"$(nproc)"
