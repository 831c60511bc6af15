#!/usr/bin/env bash
# Configures and builds vsgrasp into build/release (Release, -Werror under CI).
# Usage: scripts/build.sh [extra cmake arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
werror=OFF
if [[ "${CI:-}" == "true" ]]; then werror=ON; fi
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DVSG_WERROR="$werror" "$@" >/dev/null
cmake --build build/release -j"$(nproc)"
