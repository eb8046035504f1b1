#!/usr/bin/env bash
# The demo: installs missing packages, builds, and computes the CVT of the
# paper's Example 3 (regular octagon, rho = 1, 2000 random sites, L-BFGS(7)).
# Writes cells.vtp, sites.vtp, history.csv and cells.png (cells colored by
# mass) into the output folder.
#   scripts/demo.sh [output-dir]       (default ./out)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-$PWD/out}
build=${VTKCVT_BUILD_DIR:-$root/build}

"$root/scripts/build.sh" "$build" --target cvt_demo
mkdir -p "$out"
# Debian's VTK renders through GLX even offscreen: give it a virtual X server
# unless a display is already there.
if [ -z "${DISPLAY:-}" ] && command -v xvfb-run >/dev/null; then
  xvfb-run -a -s "-screen 0 1280x1024x24" "$build/bin/cvt_demo" "$out"
else
  "$build/bin/cvt_demo" "$out"
fi
echo "demo: results in $out"
