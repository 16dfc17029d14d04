#!/usr/bin/env bash
# Installs every Debian 12 package delam needs to build, test and run.
# Idempotent and non-interactive; run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake git pkg-config
  lammps liblammps-dev python3-lammps
  openmpi-bin libopenmpi-dev
  libeigen3-dev libhdf5-dev libsuitesparse-dev libhypre-dev
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libfmt-dev
  libgtest-dev libbenchmark-dev libfftw3-dev libnanoflann-dev
  libopencv-dev libopencv-contrib-dev
  python3-ase python3-mdanalysis python3-h5py python3-numpy python3-matplotlib
  python3-vtk9 python3-meshio
  libssl-dev chromium
  slurm-wlm munge
  pybind11-dev python3-pybind11 python3-pandas python3-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: installed ${#missing[@]} packages"
