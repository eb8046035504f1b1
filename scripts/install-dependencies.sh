#!/usr/bin/env bash
# Installs the Debian 12 packages vtkCVT needs to build, test and run its demo.
# Idempotent: when every package is already installed it does nothing (no
# apt-get at all), so reruns are fast. Needs root (or sudo) for apt-get.
set -euo pipefail

packages=(
  # toolchain
  cmake g++ make
  # libraries: VTK 9.1 (pulls python3-vtk9), CGAL 5.5, Eigen, TBB, Spectra
  libvtk9-dev libcgal-dev libeigen3-dev libtbb-dev libspectra-dev
  # TetGen: boundary-conforming tetrahedralisation of non-convex 3D domains
  libtet1.5-dev
  # JSON parser of the cvt command line's GeoJSON reader (libvtk9-dev pulls it too)
  libjsoncpp-dev
  # tests and benchmarks
  libgtest-dev libbenchmark-dev
  # the demo's offscreen picture needs an X server (Debian's VTK renders through GLX)
  xvfb xauth libgl1-mesa-dri
  # Python side: the wrapped module runs in /usr/bin/python3; pictures and tables
  python3-numpy python3-matplotlib
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-dependencies: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-dependencies: installing ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  sudo="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
