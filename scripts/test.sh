#!/usr/bin/env bash
# README command (b): set up, build, fetch the scanned test assets, run the whole test suite (ctest).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SNOWFX_BUILD_DIR:-$root/build}"
"$root/scripts/build.sh"
"$root/scripts/fetch-assets.sh"
cd "$build"
ctest --output-on-failure -j"$(nproc)" "$@"
