#!/usr/bin/env bash
# Tests scripts/iant_swap.sh end to end at a toy size (the experiment's quick: budget in the
# three grids; the swap and the rank test in worlds/iant.yaml on one simulated minute): every
# step writes what the next reads, the report holds the swap table with each condition's
# genome and the rank table, and a second run, with everything in place, runs nothing again.
#   tests/scripts/iant_swap_test.sh FORMICA
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
formica=$1
out=$(mktemp -d "${TMPDIR:-/tmp}/formica-iant-swap.XXXXXX")
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
run() {
  FORMICA_BIN=$formica QUICK=1 THREADS=2 SWAP_LAYOUTS=2 SWAP_PART=1 SWAP_SET=evaluation.duration_s=60 \
    GRID_LAYOUTS=2 RANK_LAYOUTS=2 RANK_SET=evaluation.duration_s=60 "$here/scripts/iant_swap.sh" "$out/s"
}
run > "$out/log" 2>&1 || { cat "$out/log"; fail "the script failed"; }
for g in a b c; do
  for first in 0 1; do
    [ -f "$out/s/iant/$g/part-$first/evaluations.csv" ] || fail "no swap part $first for genome $g"
  done
done
# 2 conditions' replicates x (mean, best) x 3 conditions + the 2 shipped parameter files.
[ "$(wc -l < "$out/s/rank/genomes.txt")" -eq 14 ] || { cat "$out/s/rank/genomes.txt"; fail "not 14 genomes ranked"; }
[ "$(ls "$out"/s/rank/*.iant.json | wc -l)" -eq 14 ] || fail "not every genome was run in the iAnt world"
grep -q "calibrated" "$out/s/report.md" || fail "the report has no swap row for the calibrated grid"
grep -qi "spearman" "$out/s/report.md" || fail "the report has no rank table"
# Everything in place: a second run starts nothing (each step skips what its output holds).
run > "$out/log2" 2>&1 || { cat "$out/log2"; fail "the second run failed"; }
! grep -q ": start$" "$out/log2" || { cat "$out/log2"; fail "the second run started a step again"; }
echo "iant_swap_test: ok"
