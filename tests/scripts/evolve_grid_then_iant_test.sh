#!/usr/bin/env bash
# Tests scripts/evolve_grid_then_iant.sh at a tiny size (a 4 x 2 x 1 grid GA, a 3 x 2 x 1 GA
# in worlds/iant.yaml of 20 s evaluations): both stages write every generation, the iAnt
# stage starts from the grid's mean and best genomes (its manifest lists them as initial
# inputs), a second call changes nothing, and a stage whose outputs were lost resumes
# from its checkpoint to byte-identical files; a call without OUT is refused with exit 2.
#   tests/scripts/evolve_grid_then_iant_test.sh FORMICA
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
export FORMICA=$1 GRID_POP=4 GRID_GEN=2 GRID_EVALS=1 IANT_POP=3 IANT_GEN=2 IANT_EVALS=1 THREADS=2 SEED=3
export IANT_SETS="evaluation.duration_s=20"
out=$(mktemp -d "${TMPDIR:-/tmp}/formica-grid-then-iant.XXXXXX")
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
route="$here/scripts/evolve_grid_then_iant.sh"

"$route" "$out/run" > "$out/first.log" 2>&1 || { cat "$out/first.log"; fail "the route failed"; }
for s in grid iant; do
  [ "$(($(wc -l < "$out/run/$s/generations.csv") - 1))" -eq 2 ] || fail "$s: not 2 generations"
  [ -s "$out/run/$s/mean.yaml" ] || fail "$s: no mean.yaml"
done
for g in mean best; do
  grep -A1 "\"path\": \"$out/run/grid/$g.yaml\"" "$out/run/iant/manifest.json" | grep -q '"role": "initial"' ||
    fail "the iAnt stage did not start from the grid's $g genome"
done
sums() { (cd "$out/run" && md5sum grid/generations.csv grid/mean.yaml iant/generations.csv iant/mean.yaml iant/best.yaml); }
before=$(sums)

"$route" "$out/run" > "$out/second.log" 2>&1 || fail "the second call failed"
[ "$(grep -c 'done before' "$out/second.log")" -eq 2 ] || { cat "$out/second.log"; fail "the second call ran a stage again"; }
[ "$(sums)" = "$before" ] || fail "the second call changed the outputs"

rm "$out/run/iant/generations.csv" "$out/run/iant/mean.yaml" "$out/run/iant/best.yaml"
"$route" "$out/run" > "$out/third.log" 2>&1 || { cat "$out/third.log"; fail "the resumed call failed"; }
grep -q 'grid GA.*done before' "$out/third.log" || fail "the grid stage ran again"
[ "$(sums)" = "$before" ] || fail "the resumed iAnt stage's outputs differ from the uninterrupted run's"

set +e
"$route" > /dev/null 2>&1
code=$?
set -e
[ "$code" -eq 2 ] || fail "no OUT: exit $code, not 2"
echo "1 passed, 0 failed"
