#!/usr/bin/env bash
# README command (a): set up, build, render the default scene; prints where the image is.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SNOWFX_BUILD_DIR:-$root/build}"
"$root/scripts/build.sh"
cd "$root"
"$build/bin/snowfx" render scenes/default.json -o out/default.exr "$@"
echo "default scene: $root/out/default.exr (preview: $root/out/default.png)"
