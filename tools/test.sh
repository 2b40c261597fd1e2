#!/usr/bin/env bash
# README's test command: set up, build, and run every test through CTest.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/tools/setup.sh"
"$root/tools/build.sh"
cd "${ROADFLEET_BUILD_DIR:-$root/build}"
ctest --output-on-failure -j"$(nproc)" "$@"
