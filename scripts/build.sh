#!/usr/bin/env bash
# Configures and builds vtkCVT (Release) into a build folder.
#   scripts/build.sh [build-dir] [cmake --build arguments...]
# Default build folder: ./build in the source tree. Packages are installed
# by scripts/install-dependencies.sh first (a no-op when all are present).
# With VTKCVT_WITH_PARAVIEW=1 the ParaView plugin is built too (in
# <build-dir>/paraview-plugin), after scripts/install-paraview.sh.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build}
shift || true

"$root/scripts/install-dependencies.sh"
options=()
if [ "${VTKCVT_WITH_PARAVIEW:-0}" = 1 ]; then
  "$root/scripts/install-paraview.sh"
  options+=(-DVTKCVT_BUILD_PARAVIEW_PLUGIN=ON)
fi
# Debian's /usr/bin/python3 has VTK's Python modules; a python3 first on PATH
# (e.g. pyenv) may not, and the wrapped module must match the interpreter.
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3 \
  ${options[@]+"${options[@]}"}
cmake --build "$build" -j"$(nproc)" "$@"
