#!/usr/bin/env bash
# Installs every Debian 12 package vsgrasp needs to build, test and run.
# Idempotent: packages already present are left alone. Works as root; uses sudo otherwise.
# Usage: scripts/install-deps.sh [--test]   (--test adds what only the test suite needs)
set -euo pipefail

build_pkgs=(
  build-essential cmake ninja-build ccache pkg-config git
  libeigen3-dev liburdfdom-dev liburdfdom-headers-dev
  libcgal-dev libgmp-dev libmpfr-dev
  libfcl-dev libccd-dev
  libompl-dev libboost-filesystem-dev libboost-serialization-dev libboost-system-dev
  libboost-program-options-dev
  libqhull-dev
  libsimbody-dev
  libsocketcan-dev
  libsqlite3-dev sqlite3
  nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libtbb-dev
  libnlopt-dev
  libopenmpi-dev openmpi-bin
  libjs-three  # three.js, inlined into the 3D viewer pages at run time (vsgrasp view)
)
# Only for the test suite: a real browser for the report test, the real-kernel CAN tests
# under qemu (kernel fetched as a Debian package), can-utils for log replay.
test_pkgs=(
  chromium
  qemu-system-x86 busybox-static cpio can-utils
)

want=("${build_pkgs[@]}")
if [[ "${1:-}" == "--test" ]]; then want+=("${test_pkgs[@]}"); fi

missing=()
for p in "${want[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#want[@]} packages present"
  exit 0
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
