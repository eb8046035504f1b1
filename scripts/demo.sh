#!/usr/bin/env bash
# The demo: installs missing packages, builds, and computes the CVT of the
# paper's Example 3 (regular octagon, rho = 1, 2000 random sites, L-BFGS(7)),
# then its pictures. Writes into the output folder:
#   cells.vtp, sites.vtp, history.csv  the CVT (cells with SiteId, Mass, ...)
#   cells.png              the cells colored by mass
#   example3_cells.png     colored by mass, non-hexagonal cells in blue:
#                          initial sites, Lloyd 1000 iterations, L-BFGS (Fig. 8)
#   convergence.png        F and |grad F| against iterations and seconds,
#                          Lloyd vs L-BFGS vs P-L-BFGS (Fig. 8 (g)-(k));
#                          the per-method histories in history/
#   remeshed_surface.png   the bunny remeshed by constrained CVT, with edges
#   scripts/demo.sh [output-dir]       (default ./out)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-$PWD/out}
build=${VTKCVT_BUILD_DIR:-$root/build}

"$root/scripts/build.sh" "$build" --target cvt_demo cvt_paper_planar vtkCVTFiltersPython
"$root/Examples/Pictures/make_pictures.sh" "$build" "$out"
echo "demo: results in $out"
