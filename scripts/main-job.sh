#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install what is needed, build, and run
# `vsgrasp demo` on the built-in default hand and object.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
./build/release/cli/vsgrasp demo "$@"
