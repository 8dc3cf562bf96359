#!/usr/bin/env bash
# Regenerates the README's pictures (docs/img/) with the program itself, from the built-in
# example that tools/example.sh leaves in build/example/demo: one envelope map, one state's side
# view and one camera frame of that state (120 kt, 1000 ft/min descent, 10 deg sideslip).
set -euo pipefail
cd "$(dirname "$0")/.."
jettison="${JETTISON:-./build/jettison}"
demo=build/example/demo
if [ ! -f "$demo/results/jettison.db" ]; then
  echo "readme-images: no $demo/results/jettison.db: run tools/example.sh first" >&2
  exit 2
fi
img=build/example/img
mkdir -p "$img" docs/img
"$jettison" plot "$demo/results" --series full-tank --format png -o "$img" > /dev/null
"$jettison" plot "$demo/results" --series full-tank --state 124 --format png -o "$img" > /dev/null
"$jettison" render "$demo/results" --series full-tank --state 124 --camera "$demo/camera.yaml" \
  --times 0.5 -o "$img/render-t0.5.png" > /dev/null
cp "$img/full-tank_vr_S10_T15_A1000.png" docs/img/envelope-map.png
cp "$img/full-tank_state124_side.png" docs/img/state-side.png
cp "$img/render-t0.5.png" docs/img/render.png
echo "docs/img/envelope-map.png, docs/img/state-side.png, docs/img/render.png"
