#!/usr/bin/env bash
# README command (b): set up, build, fetch the scanned test assets, run the whole test suite (ctest).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SNOWFX_BUILD_DIR:-$root/build}"
"$root/scripts/build.sh"
"$root/scripts/fetch-assets.sh"
cd "$build"
ctest --output-on-failure -j"$(nproc)" "$@"
# The sanitizer job: ASan + UBSan in a second build directory, parser, mesh
# I/O, plugin ABI, CLI, cache and reliability tests, and the fuzz targets.
# SNOWFX_SANITIZE_JOB=0 skips it (a quick local run of the main suite only).
if [ "${SNOWFX_SANITIZE_JOB:-1}" != 0 ]; then
  "$root/scripts/sanitize.sh"
fi
