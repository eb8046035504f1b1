#!/usr/bin/env bash
# Installs Debian 12's ParaView 5.11 for building and testing vtkCVT's
# ParaView plugin (VTKCVT_BUILD_PARAVIEW_PLUGIN). Idempotent: a no-op when
# everything is in place. Needs root (or sudo) for apt-get.
#
# paraview and paraview-dev (pvbatch, ParaView's own VTK, MPI) install
# beside the system VTK. Their Python package python3-paraview conflicts
# with python3-vtk9 (installing it would remove libvtk9-dev), and ParaView's
# CMake files refer to its files. So python3-paraview is unpacked, not
# installed, into a private prefix, beside links to the installed files of
# paraview and paraview-dev (ParaView's CMake files find everything relative
# to themselves, so all three must appear under one prefix):
#   <prefix>/usr/lib/x86_64-linux-gnu/cmake/paraview-5.11   ParaView_DIR
#   <prefix>/usr/lib/python3/dist-packages                  PYTHONPATH for pvbatch
#   scripts/install-paraview.sh [prefix]      (default /opt/vtkcvt-paraview,
#                                              or $VTKCVT_PARAVIEW_PREFIX)
set -euo pipefail
prefix=${1:-${VTKCVT_PARAVIEW_PREFIX:-/opt/vtkcvt-paraview}}

sudo=""
if [ "$(id -u)" -ne 0 ]; then
  sudo="sudo"
fi
export DEBIAN_FRONTEND=noninteractive

packages=(paraview paraview-dev openmpi-bin)
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-paraview: installing ${missing[*]}"
  $sudo apt-get update -q
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

version=$(dpkg-query -W -f='${Version}' paraview)
stamp="$prefix/.unpacked-$version"
if [ -f "$stamp" ]; then
  echo "install-paraview: ParaView $version present, unpacked in $prefix"
  exit 0
fi
echo "install-paraview: unpacking python3-paraview $version into $prefix"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
chmod 755 "$work"
# apt-get download drops root for the download when _apt may write there.
if id _apt >/dev/null 2>&1; then
  chown _apt "$work" 2>/dev/null || true
fi
(cd "$work" && apt-get download -q "python3-paraview=$version")
$sudo mkdir -p "$prefix"
$sudo dpkg -x "$work"/python3-paraview_*.deb "$prefix"
# The installed packages' files, linked into the prefix (thousands of
# files: one process for all of them).
dpkg -L paraview paraview-dev | $sudo /usr/bin/python3 -c '
import os, sys
prefix = sys.argv[1]
for line in sys.stdin:
    path = line.rstrip("\n")
    if os.path.isfile(path) or os.path.islink(path):
        link = prefix + path
        os.makedirs(os.path.dirname(link), exist_ok=True)
        if os.path.lexists(link):
            os.remove(link)
        os.symlink(path, link)
' "$prefix"
$sudo touch "$stamp"
echo "install-paraview: done (ParaView_DIR=$prefix/usr/lib/x86_64-linux-gnu/cmake/paraview-5.11)"
