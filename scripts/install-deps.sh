#!/usr/bin/env bash
# Installs every Debian 12 package that demix needs to build, test and plot.
# Idempotent: packages already present are left as they are. Run as root.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config
  libeigen3-dev libgmsh-dev libtomlplusplus-dev libcli11-dev libfmt-dev
  nlohmann-json3-dev libvtk9-dev libhdf5-dev zlib1g-dev
  libopenmpi-dev openmpi-bin
  libgtest-dev libgmock-dev libbenchmark-dev hdf5-tools
  clang-14 libclang-rt-14-dev libomp-14-dev
  python3 python3-matplotlib python3-numpy python3-vtk9
  python3-dev pybind11-dev python3-pybind11 python3-pytest
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]})); then
  if [[ $(id -u) -ne 0 ]]; then
    echo "install-deps: missing packages: ${missing[*]}; run this script as root" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
echo "install-deps: all ${#packages[@]} packages present"
