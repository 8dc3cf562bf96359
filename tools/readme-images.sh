#!/usr/bin/env bash
# Regenerates the README's pictures (docs/img/) with the program itself, from the built-in
# example that tools/example.sh leaves in build/example/demo: the empty tank's envelope map at
# no sideslip, and one state's side view and camera frame (90 kt, 1000 ft/min descent: the
# tank pitches nose up back into its pylon); then that run's report (`jettison report`), its
# front page and that state's page with its 3D view, as headless Chromium shows them (the
# browser test tests/report/test_report_browser.py takes the pictures, after its checks: it
# needs chromium, chromium-driver, python3-selenium and libjs-three).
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
"$jettison" plot "$demo/results" --series empty --format png -o "$img" > /dev/null
"$jettison" plot "$demo/results" --series empty --state 72 --format png -o "$img" > /dev/null
"$jettison" render "$demo/results" --series empty --state 72 --camera "$demo/camera.yaml" \
  --times 0.3 -o "$img/render-t0.3.png" > /dev/null
cp "$img/empty_vr_S0_T15_A1000.png" docs/img/envelope-map.png
cp "$img/empty_state72_side.png" docs/img/state-side.png
cp "$img/render-t0.3.png" docs/img/render.png
if ! log="$(/usr/bin/python3 tests/report/test_report_browser.py "$jettison" build/example/report-browser \
              --run "$demo/results" --screenshots "$img" 2>&1)"; then
  printf '%s\n' "$log" | grep -v '^ok ' >&2
  echo "readme-images: the report's pictures were not taken (tests/report/test_report_browser.py)" >&2
  exit 1
fi
cp "$img/report-front.png" docs/img/report-front.png
cp "$img/report-state.png" docs/img/report-state.png
echo "docs/img/envelope-map.png, docs/img/state-side.png, docs/img/render.png,"
echo "docs/img/report-front.png, docs/img/report-state.png"
