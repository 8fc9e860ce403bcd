#!/usr/bin/env bash
# Installs the Debian packages meshdenoise needs. Safe to re-run.
#   --with-peers  also the peer tools of the benchmark's peers manifest (tools/bench/peers/):
#                 VTK's Python module, MeshLab and the X virtual framebuffer meshlabserver needs.
set -euo pipefail
with_peers=0
for arg in "$@"; do
  case "$arg" in
    --with-peers) with_peers=1 ;;
    *) echo "install-deps.sh: unknown option '$arg' (only --with-peers)" >&2; exit 2 ;;
  esac
done
pkgs=(build-essential cmake ninja-build pkg-config libeigen3-dev libcgal-dev libcli11-dev
      libsuitesparse-dev libgtest-dev libgmock-dev libbenchmark-dev python3 python3-numpy
      libtbb-dev libosmesa6-dev libpng-dev libfreetype-dev fonts-dejavu-core
      # the Python module (python/) and its tests; meshio and Open3D are optional at run time
      python3-dev pybind11-dev python3-pybind11 python3-pytest python3-meshio python3-open3d
      python3-matplotlib python3-distributed
      # BLAS under CHOLMOD's supernodal factor (vertex systems from 200K rows): OpenBLAS's serial
      # build, 2.4x the reference BLAS at 556K rows; its threaded builds spin on shared cores
      libopenblas0-serial)
if ((with_peers)); then pkgs+=(python3-vtk9 meshlab xvfb xauth); fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update
  $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi
