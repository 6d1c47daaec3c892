#!/usr/bin/env bash
# Installs the Debian 12 packages snowfx needs, only those that are missing.
# Idempotent; runs one `apt-get update` at most; says what it installs.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libembree-dev libtbb-dev
  libopenimageio-dev openimageio-tools
  libpng-dev  # snowfx flake: its PNG without loading OpenImageIO
  libopencolorio-dev
  libopenvdb-dev libboost-iostreams-dev
  libglm-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev
  ccache
  python3 python3-numpy blender
  ffmpeg    # snowfx movie: frames -> H.264 video
)
# npm (for the scanned test assets) only when no node/npm is on the machine:
# an existing Node.js bundles npm and conflicts with Debian's package.
command -v npm >/dev/null 2>&1 || PACKAGES+=(npm)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${#missing[@]} missing package(s): ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: not root and no sudo; install: ${missing[*]}" >&2; exit 1; }
  SUDO=sudo
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
