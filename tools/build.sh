#!/usr/bin/env bash
# Configures and builds roadfleet into build/ (ccache, Ninja).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${ROADFLEET_BUILD_DIR:-$root/build}
export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache}
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" >/dev/null
cmake --build "$build" -j"$(nproc)"
