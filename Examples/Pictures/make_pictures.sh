#!/usr/bin/env bash
# The demo's results and pictures, from a built tree (scripts/demo.sh builds
# it, then calls this; the demo_pictures test calls it too):
#   cells.vtp sites.vtp history.csv cells.png   cvt_demo: Example 3, L-BFGS(7)
#   example3_cells.png   cells colored by mass, non-hexagonal ones in blue
#                        (initial, Lloyd 1000 iterations, L-BFGS), paper Fig. 8
#   convergence.png      F and |grad F| against iterations and seconds for
#                        Lloyd, L-BFGS, P-L-BFGS (paper Fig. 8 (g)-(k)), from
#                        history/example3_<method>.csv
#   remeshed_surface.png the Stanford bunny and its constrained-CVT remesh
#                        (vtkCCVTRemesher, 1500 vertices), edges drawn;
#                        the remesh in bunny_remesh.vtp
#   Examples/Pictures/make_pictures.sh BUILD_DIR OUTPUT_DIR
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=$(cd "$1" && pwd)
out=$2
mkdir -p "$out"

# Debian's VTK renders through GLX even offscreen: a virtual X server when
# there is no display.
render() {
  if [ -z "${DISPLAY:-}" ] && command -v xvfb-run >/dev/null; then
    xvfb-run -a -s "-screen 0 1280x1024x24" "$@"
  else
    "$@"
  fi
}

render "$build/bin/cvt_demo" "$out"
PYTHONPATH="$build/lib/python3/dist-packages" \
  render /usr/bin/python3 "$root/Examples/Pictures/example3_cells.py" "$out/example3_cells.png"
/usr/bin/python3 "$root/Examples/Pictures/convergence.py" \
  "$build/Examples/Paper/cvt_paper_planar" "$out"
PYTHONPATH="$build/lib/python3/dist-packages" \
  render /usr/bin/python3 "$root/Examples/Pictures/remeshed_surface.py" \
  "$root/Testing/Data/bunny.off" 1500 "$out/remeshed_surface.png" "$out/bunny_remesh.vtp"
