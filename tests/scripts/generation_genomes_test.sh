#!/usr/bin/env bash
# Tests scripts/generation_genomes.py on a tiny GA (paper grid, 6 teams x 3 generations x 1
# evaluation): it writes a best and a mean parameter file for every generation, each of which
# formica accepts, and the last generation's are evolve's own best.yaml and mean.yaml in
# value (they evaluate to the same numbers on the same seed); a table that is no evolve table
# is refused.
#   tests/scripts/generation_genomes_test.sh FORMICA PYTHON
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
formica=$1 python=$2
out=$(mktemp -d "${TMPDIR:-/tmp}/formica-generation-genomes.XXXXXX")
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
world=$here/worlds/paper-grid.yaml

"$formica" evolve --world "$world" --population 6 --generations 3 --evaluations 1 --seed 5 --threads 2 \
  --out "$out/evo" > "$out/evolve.log" 2>&1 || { cat "$out/evolve.log"; fail "evolve"; }
"$python" "$here/scripts/generation_genomes.py" "$out/evo/generations.csv" "$out/genomes" > "$out/list" ||
  fail "the script failed"
[ "$(wc -l < "$out/list")" -eq 6 ] || { cat "$out/list"; fail "not 2 files for each of 3 generations"; }
for g in 001 002 003; do
  for k in best mean; do
    grep -qx "$out/genomes/gen-$g-$k.yaml" "$out/list" || fail "gen-$g-$k.yaml not listed"
  done
done
"$formica" validate "$world" "$out"/genomes/*.yaml > "$out/validate.log" 2>&1 || { cat "$out/validate.log"; fail "validate"; }
# What a parameter file runs: its evaluation's mean, sd and per-metric means (not its path or time).
runs() {
  "$formica" evaluate --world "$world" --params "$1" --replicates 5 --seed 9 --format json |
    "$python" -c "import json, sys; j = json.load(sys.stdin); print(repr((j['mean'], j['sd'], j['metrics_mean'])))"
}
for k in best mean; do
  [ "$(runs "$out/genomes/gen-003-$k.yaml")" = "$(runs "$out/evo/$k.yaml")" ] ||
    fail "generation 3's $k genome does not run what evolve's $k.yaml runs"
done
printf 'generation,best\n1,2\n' > "$out/not-evolve.csv"
if "$python" "$here/scripts/generation_genomes.py" "$out/not-evolve.csv" "$out/x" 2> "$out/err"; then
  fail "a table without genomes was accepted"
fi
grep -q "no best.GENE columns" "$out/err" || { cat "$out/err"; fail "the refusal does not say why"; }
echo "generation_genomes_test: ok"
