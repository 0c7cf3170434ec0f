#!/usr/bin/env bash
# Installs the Debian packages this project needs, only those that are missing.
# Quiet and idempotent: a no-op when everything is there.
set -euo pipefail
packages=(
  g++ gfortran cmake make
  libeigen3-dev libsundials-dev
  googletest libgtest-dev libbenchmark-dev
  python3-matplotlib python3-numpy gnuplot-nox
  libopenmpi-dev openmpi-bin
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "bootstrap: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
