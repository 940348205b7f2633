#!/usr/bin/env bash
# The reality-gap study of docs/reality-gap.md, end to end (about 25 minutes on 2 cores):
# calibrate the grid from the camera-mode physics world (the highest fidelity: its detection
# miss rate and positional error both emerge), evolve in the calibrated grid, and compare
# the error-free and the calibrated genomes across grid, calibrated grid and three
# physics worlds (perfect localisation, odometry, camera) on 30 paired layouts.
#   scripts/reality_gap.sh [OUT]   (default runs/reality-gap; FORMICA_BIN names another binary)
# The sizes of the study's run are the defaults; smaller ones (tests/scripts/reality_gap_test.sh)
# are REPLICATES (30: paired layouts of calibrate and compare), POPULATION, GENERATIONS and
# EVALUATIONS (100, 100, 8: the GA) and SET (a key=value given to calibrate and compare, e.g.
# evaluation.duration_s=60).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-runs/reality-gap}
bin=${FORMICA_BIN:-build/bin/formica}
replicates=${REPLICATES:-30}
set_args=()
[ -n "${SET:-}" ] && set_args=(--set "$SET")
mkdir -p "$out"
t0=$(date +%s)
$bin calibrate --world worlds/paper-physics-camera.yaml --params worlds/params/paper-evolved.yaml \
  --grid worlds/paper-grid.yaml --replicates "$replicates" --seed 1 "${set_args[@]}" --out "$out/paper-grid-calibrated.yaml"
t1=$(date +%s)
$bin evolve --world "$out/paper-grid-calibrated.yaml" --population "${POPULATION:-100}" \
  --generations "${GENERATIONS:-100}" --evaluations "${EVALUATIONS:-8}" --seed 1 --out "$out/evolve-calibrated"
t2=$(date +%s)
cp "$out/evolve-calibrated/mean.yaml" "$out/calibrated-evolved.yaml"
$bin compare --params worlds/params/paper-evolved.yaml --params "$out/calibrated-evolved.yaml" \
  --worlds "worlds/paper-grid.yaml,$out/paper-grid-calibrated.yaml,worlds/paper-physics-perfect.yaml,worlds/paper-physics.yaml,worlds/paper-physics-camera.yaml" \
  --replicates "$replicates" --seed 2 "${set_args[@]}" --out "$out/compare"
t3=$(date +%s)
echo "wall: calibrate $((t1 - t0)) s, evolve $((t2 - t1)) s, compare $((t3 - t2)) s" | tee "$out/wall.txt"
