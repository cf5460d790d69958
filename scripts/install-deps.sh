#!/usr/bin/env bash
# Installs every Debian 12 package hjtab needs to build, test, benchmark and plot.
# Idempotent: packages already present are skipped, and it prints nothing when all are there.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkgconf git ccache
  libeigen3-dev libsuitesparse-dev libboost-serialization-dev
  catch2 libbenchmark-dev
  libzfp-dev zfp libzstd-dev libxxhash-dev
  libhdf5-dev libmatio-dev libzip-dev
  libnanoflann-dev libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  pybind11-dev python3-dev python3-numpy python3-h5py python3-scipy python3-matplotlib python3-pytest
  libopenmpi-dev openmpi-bin
  clang libclang-rt-14-dev
  chromium
  coinor-libipopt-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages (${missing[*]}); run as root" >&2
  exit 1
fi
echo "install-deps: installing ${#missing[@]} package(s): ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
