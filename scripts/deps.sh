#!/usr/bin/env bash
# Install the Debian packages shimmy needs, only those that are missing; more packages given as
# arguments are installed the same way (scripts/fuzz.sh: clang's libFuzzer).
set -euo pipefail
packages=("$@" build-essential cmake pkg-config libsundials-dev liblapacke-dev libopenblas-dev
          libinih-dev libcjson-dev libminizip-dev libxml2-dev unzip gnuplot-nox libopenmpi-dev openmpi-bin
          python3-numpy python3-scipy python3-dev python3-venv python3-cffi python3-pytest
          python3-setuptools python3-wheel python3-matplotlib auto-07p gfortran)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "shimmy: installing Debian packages: ${missing[*]}" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi
