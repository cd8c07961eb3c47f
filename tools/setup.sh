#!/usr/bin/env bash
# Installs what building, testing and the tools need on Debian 12, and
# creates the Python virtual environment for the plotting/monitoring tools.
# A no-op when everything is already there. Safe to run repeatedly.
set -euo pipefail
cd "$(dirname "$0")/.."

DEBIAN_PACKAGES=(
  g++ make cmake ninja-build git pkg-config python3 python3-venv
  libeigen3-dev libceres-dev liblcm-dev liblcm-bin liblcm-java default-jdk-headless
  liborocos-kdl-dev liburdfdom-dev libyaml-cpp-dev
  clang-14 libclang-rt-14-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-dev pybind11-dev python3-numpy python3-pytest
  iproute2 util-linux
  dpkg-dev file mmdebstrap
)

missing=()
for p in "${DEBIAN_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# Python tools (plots, monitors) live in .venv, pinned by tools/requirements.txt.
if [ -f tools/requirements.txt ]; then
  stamp=.venv/.requirements-installed
  if [ ! -x .venv/bin/python ] || ! cmp -s tools/requirements.txt "$stamp"; then
    echo "setup: creating the Python environment in .venv"
    python3 -m venv .venv
    .venv/bin/pip install -q --disable-pip-version-check -r tools/requirements.txt
    cp tools/requirements.txt "$stamp"
  fi
fi
