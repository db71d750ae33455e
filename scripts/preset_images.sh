#!/usr/bin/env bash
# Renders scenes/presets.json (one block per camera preset, a few frames each
# from t = 1.15 s, the pitcher in his delivery) and copies each block's first
# frame to docs/images/preset_<name>.png. A night variant of each goes to
# docs/images/preset_<name>_night.png with --night.
# Usage: scripts/preset_images.sh [path/to/legotracker] [--night]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${1:-$root/build/release/legotracker}"
night="${2:-}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
scene="$root/scenes/presets.json"
suffix=""
if [[ "$night" == "--night" ]]; then
  scene="$out/presets_night.json"
  sed 's/"lighting": "day"/"lighting": "night"/' "$root/scenes/presets.json" > "$scene"
  suffix="_night"
fi
"$bin" render "$scene" --out "$out/render"
for name in center_field high_side high_home high_first pitcher_side batter_side; do
  cp "$out/render/$name/frame_000000.png" "$root/docs/images/preset_${name}${suffix}.png"
done
echo "wrote docs/images/preset_*${suffix}.png"
