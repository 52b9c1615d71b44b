#!/bin/sh
# Installs the Debian 12 packages geardyn builds, runs and tests with, and
# only those that are missing (a machine that has them all is not touched).
# Run as root, or with sudo available.
set -eu
packages="build-essential cmake pkg-config
  libinih-dev libcjson-dev libcmocka-dev liblapacke-dev libgsl-dev libfftw3-dev
  nettle-dev
  libcairo2-dev libpango1.0-dev libpng-dev fonts-dejavu-core
  libosmesa6-dev libcglm-dev libwebp-dev
  chromium
  libopenmpi-dev openmpi-bin
  clang libclang-rt-14-dev"
missing=""
for p in $packages; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" ||
    missing="$missing $p"
done
[ -z "$missing" ] && exit 0
as_root=""
[ "$(id -u)" -eq 0 ] || as_root="sudo"
echo "installing:$missing" >&2
$as_root apt-get update -qq
DEBIAN_FRONTEND=noninteractive $as_root apt-get install -y -qq $missing
