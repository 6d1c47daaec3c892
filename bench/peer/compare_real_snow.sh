#!/usr/bin/env bash
# Peer comparison (not a test): scenes/dragon.json rendered by snowfx next to
# the same dragon covered by Blender 3.4's bundled Real Snow add-on and
# rendered by Cycles with the same camera, sun, sky and colours, at the same
# samples per pixel; rows: the whole frame, 3x crops of the head and of the
# back coil. Needs blender (scripts/install-deps.sh), oiiotool and the
# scanned dragon (scripts/fetch-assets.sh).
#   bench/peer/compare_real_snow.sh [OUT_DIR] [SPP]     (default out/peer, 64)
# Writes OUT_DIR/side_by_side.png (left snowfx, right Real Snow + Cycles).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="${1:-$root/out/peer}"
spp="${2:-64}"
snowfx="${SNOWFX:-$root/build/bin/snowfx}"
scene="$root/scenes/dragon.json"
for tool in blender oiiotool; do
  command -v "$tool" >/dev/null || { echo "compare_real_snow: $tool not found (scripts/install-deps.sh)" >&2; exit 1; }
done
[ -x "$snowfx" ] || { echo "compare_real_snow: $snowfx not built (scripts/build.sh)" >&2; exit 1; }
[ -f "$root/assets/stanford-dragon/dragon_vrip.ply" ] || { echo "compare_real_snow: no dragon scan (scripts/fetch-assets.sh)" >&2; exit 1; }
mkdir -p "$out"

"$snowfx" render "$scene" --spp "$spp" -o "$out/snowfx_####.exr" --progress none
blender -b --factory-startup --python "$root/bench/peer/real_snow_dragon.py" -- "$scene" "$out/real_snow.png" "$spp" \
  2>&1 | grep -E "real_snow:|Error|error" || true
[ -f "$out/real_snow.png" ] || { echo "compare_real_snow: Blender wrote no image" >&2; exit 1; }

# Crops in fractions of the frame (the dragon's head, its back coil), each a
# third of the frame in size, enlarged 3x to the frame size.
read -r W H < <(oiiotool "$out/snowfx_0001.png" --echo "{TOP.width} {TOP.height}")
cw=$(( W / 3 )); ch=$(( H / 3 ))
crop() {  # image, x-fraction, y-fraction, output
  local x y
  x=$(awk -v w="$W" -v f="$2" 'BEGIN{printf "%d", w*f}')
  y=$(awk -v h="$H" -v f="$3" 'BEGIN{printf "%d", h*f}')
  oiiotool "$1" --cut "${cw}x${ch}+${x}+${y}" --resize:filter=box "$(( cw * 3 ))x$(( ch * 3 ))" -o "$4"
}
for name in snowfx_0001 real_snow; do
  crop "$out/$name.png" 0.28 0.145 "$out/${name}_head.png"
  crop "$out/$name.png" 0.45 0.28 "$out/${name}_coil.png"
done
# RGB only: Blender's PNG has alpha, ours not (a mosaic of both came out blank).
rgb=()
for name in snowfx_0001 real_snow snowfx_0001_head real_snow_head snowfx_0001_coil real_snow_coil; do
  rgb+=("$out/$name.png" --ch R,G,B)
done
oiiotool "${rgb[@]}" --mosaic:pad=4 2x3 -o "$out/side_by_side.png"
echo "compare_real_snow: wrote $out/side_by_side.png (left snowfx, right Real Snow + Cycles; rows: frame, head 3x, back coil 3x)"
