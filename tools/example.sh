#!/usr/bin/env bash
# Builds Jettison (Release) and runs the example cases end to end: the fuel tank's polar from 40
# OpenFOAM force histories, then queries and exports it; and step 1 with real CFD (OpenFOAM
# cases of a box fuselage written, run and collected into a force polar and a difference-vector
# polar). Outputs go to build/example/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
out=build/example
mkdir -p "$out"
./build/jettison polar build examples/tank/polar.yaml -o "$out/tank.h5"
./build/jettison polar info "$out/tank.h5"
echo "--- leave-one-out errors of every method on the same samples:"
./build/jettison polar cv examples/tank/polar.yaml 2>/dev/null
echo "--- polar lookup at alpha 20 deg, beta -30 deg:"
./build/jettison polar lookup "$out/tank.h5" --alpha 20 --beta -30 --json
./build/jettison polar export "$out/tank.h5" -o "$out/tank.csv"
echo "--- step 1 with real CFD: OpenFOAM cases written, run and collected (examples/fuselage-cfd):"
cfd="$out/fuselage-cfd"
rm -rf "$cfd" && mkdir -p "$cfd" && cp -r examples/fuselage-cfd/case.yaml examples/fuselage-cfd/template "$cfd/"
./build/jettison cfd setup "$cfd/case.yaml"
./build/jettison cfd run "$cfd/case.yaml" -j "$(nproc)"
./build/jettison cfd collect "$cfd/case.yaml"
echo "--- difference vector at the mount point, fuselage at alpha 5 deg, beta 10 deg:"
./build/jettison polar lookup "$cfd/mount.h5" --alpha 5 --beta 10 --json
echo "--- step 2 for one flight state: a Puma at 80 kt, 500 ft/min down releases the tank:"
drop="$out/tank-drop"
mkdir -p "$drop"
# the case names the helicopter data relative to the source tree; here it runs beside tank.h5
# with its own copy of that data set: a file outside the case's folder is warned about, by every
# command that reads the case
cp data/helicopters/puma.yaml "$drop/puma.yaml"
sed "s|\.\./\.\./data/helicopters/||" examples/tank-drop/case.yaml > "$drop/case.yaml"
cp "$out/tank.h5" "$drop/tank.h5"
# the meshes first: a case with a clearance section bounds its flights by the helicopter's
# danger volume and checks the store on its carriage
python3 tools/make_example_meshes.py "$drop/meshes"
./build/jettison trim "$drop/case.yaml" --V 80kt --R 500ft/min --S 0deg --T ISA+15 --A 1000ft
./build/jettison drop "$drop/case.yaml" --V 80kt --R 500ft/min --S 0deg --T ISA+15 --A 1000ft \
  -o "$drop/drop.csv"
echo "--- step 3: the tank's mesh along that trajectory against the helicopter's parts:"
./build/jettison mesh info "$drop/meshes/tank.stl" --mass 300kg
./build/jettison drop "$drop/case.yaml" --V 80kt --R 500ft/min --S 0deg --T ISA+15 --A 1000ft \
  -o "$drop/drop.h5" > /dev/null
./build/jettison clear "$drop/case.yaml" "$drop/drop.h5" --history "$drop/distance.csv"
echo "--- a hover release beside it (JSON):"
./build/jettison drop "$drop/case.yaml" --V 0kt --R 0ft/min --T ISA+15 --A 1000ft \
  -o "$drop/hover.h5" > /dev/null
./build/jettison clear "$drop/case.yaml" "$drop/drop.h5" "$drop/hover.h5" --json
echo "--- the whole envelope of the case: 77 flight states, full and empty tank (docs/envelope.md):"
./build/jettison plan "$drop/case.yaml"
./build/jettison run "$drop/case.yaml" -o "$drop/results"
head -4 "$drop/results/summary-full-tank.csv"
echo "--- the built-in example, no data of your own: a ROBIN-fuselage helicopter (226k triangles),"
echo "    a 3 m drop tank, polars estimated without CFD, 240 flight states (docs/example.md):"
rm -rf "$out/demo"
./build/jettison example "$out/demo"
./build/jettison run "$out/demo/case.yaml"
echo "--- what a person looks at (docs/plots.md, docs/gltf.md, docs/render.md): the envelope maps,"
echo "    and one state (90 kt, 1000 ft/min descent, no sideslip, the empty tank pitching back"
echo "    into its pylon) as plots, a 3D file and camera frames:"
demo="$out/demo/results"
./build/jettison plot "$demo" > /dev/null
./build/jettison plot "$demo" --series empty --state 72 > /dev/null
./build/jettison view "$demo" --series empty --state 72
./build/jettison render "$demo" --series empty --state 72 --camera "$out/demo/camera.yaml"
echo "--- the clearance report (docs/report.md): one static HTML folder, opens from disk:"
./build/jettison report "$demo" --camera "$out/demo/camera.yaml"
echo "--- the probability of a collision (docs/uncertainty.md): the same case at no sideslip,"
echo "    each state flown again with 20 samples of the tank's mass, c.g., release delay, lift"
echo "    and the fuselage's gust:"
python3 - "$out/demo/case.yaml" "$out/demo/uncertainty.yaml" <<'PY'
import sys
s = open(sys.argv[1]).read()
for old, new in [("S: [-30 deg, -15 deg, 0 deg, 15 deg, 30 deg]", "S: [0 deg]"),
                 ("V: {from: 0 kt, to: 150 kt, step: 30 kt}", "V: {from: 60 kt, to: 150 kt, step: 30 kt}")]:
    if s.count(old) != 2:
        sys.exit("example.sh: the example case changed: '%s' is not in both series" % old)
    s = s.replace(old, new)
i = s.index("\nenvelope:")
s = s[:i] + """
uncertainty:
  samples: 20
  seed: 1
  parameters:
    - {key: store.mass, distribution: normal, sigma: 3 %}
    - {key: "store.cg_offset[0]", distribution: normal, sigma: 20 mm}
    - {key: store.release.delay, distribution: uniform, from: 0.03 s, to: 0.08 s}
    - {key: store.polar_scale.CZ, distribution: normal, sigma: 10 %, truncate: 3}
    - {key: interaction.difference_vector.scale, distribution: uniform, from: 0.8, to: 1.2}""" + s[i:]
open(sys.argv[2], "w").write(s)
PY
uq="$out/demo/results-uncertainty"
./build/jettison run "$out/demo/uncertainty.yaml" -o "$uq"
./build/jettison plot "$uq" > /dev/null
./build/jettison report "$uq" --states worst:3
./build/jettison view "$uq" --series empty --state 14 --sample worst
head -3 "$uq/uncertainty/sensitivity-empty.csv"
echo "The summaries (one row per flight state: verdict, separation, closest pass, minimum distance,"
echo "  contact, energies): $demo/summary-part-full.csv, $demo/summary-empty.csv"
echo "The plots: $demo/plots/ (<series>_vr_S.._T.._A...png: one V-R map per slice;"
echo "  empty_state72_{distance,side,top}.png); the 3D file (glTF, opens in Blender or any"
echo "  glTF viewer): $demo/views/empty-state-72.glb; the camera frames: $demo/renders/"
echo "The report: $demo/report/index.html (front page, every state, a page per critical state"
echo "  with its 3D view)"
echo "With the uncertainty: $uq/summary-*.csv (p_collision and its bounds, the d_pass quantiles,"
echo "  the worst sample), $uq/uncertainty/ (a samples file per state, the parameters ranked),"
echo "  $uq/plots/*_vr_p_*.png (the probability maps)"
