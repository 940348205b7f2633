#!/usr/bin/env bash
# Tests scripts/reality_gap.sh end to end at a toy size (2 paired layouts of one simulated
# minute, a GA of 4 teams x 2 generations x 1 evaluation): calibrate writes a grid world that
# formica accepts and that carries the fitted errors, the GA runs in it, and compare scores both
# genomes in all five worlds on the same layouts; the wall times are recorded.
#   tests/scripts/reality_gap_test.sh FORMICA
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
formica=$1
out=$(mktemp -d "${TMPDIR:-/tmp}/formica-reality-gap.XXXXXX")
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

FORMICA_BIN=$formica REPLICATES=2 POPULATION=4 GENERATIONS=2 EVALUATIONS=1 SET=evaluation.duration_s=60 \
  "$here/scripts/reality_gap.sh" "$out/rg" > "$out/log" 2>&1 || { cat "$out/log"; fail "the script failed"; }
world=$out/rg/paper-grid-calibrated.yaml
"$formica" validate "$world" > /dev/null || fail "calibrate's world is refused"
grep -q "detection_miss_rate" "$world" || fail "calibrate's world carries no fitted detection error"
[ "$(($(wc -l < "$out/rg/evolve-calibrated/generations.csv") - 1))" -eq 2 ] || fail "the GA did not run 2 generations"
summary=$out/rg/compare/summary.csv
# Two genomes in five worlds: ten rows, each of 2 evaluations, none failed.
[ "$(($(wc -l < "$summary") - 1))" -eq 10 ] || { cat "$summary"; fail "compare's summary is not 2 genomes x 5 worlds"; }
awk -F, 'NR > 1 && ($4 != 2 || $5 != 0) { bad = 1 } END { exit bad }' "$summary" || fail "a row is not 2 clean evaluations"
for w in paper-grid paper-grid-calibrated paper-physics-perfect paper-physics paper-physics-camera; do
  grep -q ",$w," "$summary" || fail "no row for $w"
done
grep -q "^wall: calibrate [0-9]* s, evolve [0-9]* s, compare [0-9]* s$" "$out/rg/wall.txt" || fail "no wall times"
echo "reality_gap_test: ok"
