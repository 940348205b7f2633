#!/usr/bin/env bash
# The DDSA's run check (issue 19), run by scripts/test_install_plugin.sh with
# FORMICA (the installed formica, then the build tree's), PLUGIN (examples/ddsa's
# libformica_ddsa.so built against that formica in a clean folder), PROJECT
# (examples/ddsa) and WORK (a scratch folder). Through --plugin and through a world
# file's plugins: key: grid evaluations of worlds/paper-grid.yaml on a few layouts,
# a short physics evaluation, a small evolve of the ring spacing; each must give
# identical files on 1 and 2 threads. Also the example's own unit tests where built.
set -euo pipefail
src=$(cd "$PROJECT/../.." && pwd)
fail() { echo "ddsa_check: FAIL: $*" >&2; exit 1; }
params=$PROJECT/ddsa-params.yaml

# The example's unit tests (built beside the plug-in when GoogleTest is installed).
if [[ -x $(dirname "$PLUGIN")/ddsa_test ]]; then
  "$(dirname "$PLUGIN")/ddsa_test" --gtest_brief=1 >"$WORK/unit.log" 2>&1 || { cat "$WORK/unit.log" >&2; fail "ddsa_test"; }
fi

# formica plugins names the controller, its parameter and settings, and the file.
"$FORMICA" plugins --plugin "$PLUGIN" >"$WORK/plugins.txt"
grep -F "ddsa ($(readlink -f "$PLUGIN")): " "$WORK/plugins.txt" >/dev/null || { cat "$WORK/plugins.txt" >&2; fail "ddsa not listed with its file"; }
grep -q "ring_spacing" "$WORK/plugins.txt" || fail "ring_spacing not listed"
grep -q "return_when_done" "$WORK/plugins.txt" || fail "the settings are not listed"

# NAME FILES CMD...: runs CMD with --threads 1 and 2 (--out WORK/NAME-T) and
# requires each of FILES to be identical between the two.
twice() {
  local name=$1 files=$2
  shift 2
  for t in 1 2; do
    "$@" --threads "$t" --out "$WORK/$name-$t" >"$WORK/$name-$t.log" 2>&1 || { cat "$WORK/$name-$t.log" >&2; fail "$name --threads $t"; }
  done
  for f in $files; do
    cmp -s "$WORK/$name-1/$f" "$WORK/$name-2/$f" || fail "$name: $f differs between --threads 1 and 2"
  done
  grep -m1 "per evaluation" "$WORK/$name-1.log" || true
}

# Grid: the paper's world through --plugin, 4 layouts; every one collects something.
twice grid evaluations.csv "$FORMICA" evaluate --plugin "$PLUGIN" --world "$src/worlds/paper-grid.yaml" \
  --set robots.controller=ddsa --params "$params" --replicates 4 --seed 7
awk -F, 'NR > 1 && $5 + 0 <= 0 { bad = 1 } END { exit bad }' "$WORK/grid-1/evaluations.csv" || fail "a grid evaluation collected nothing"

# The example's world file with its plugins: key (pointed at this PLUGIN): the same
# results (its settings are the defaults).
sed "s#^plugins: .*#plugins: [$PLUGIN]#" "$PROJECT/ddsa-grid.yaml" >"$WORK/ddsa-grid.yaml"
"$FORMICA" evaluate --world "$WORK/ddsa-grid.yaml" --params "$params" --replicates 4 --seed 7 --threads 2 \
  --out "$WORK/grid-file" >"$WORK/grid-file.log" 2>&1 || { cat "$WORK/grid-file.log" >&2; fail "evaluate ddsa-grid.yaml"; }
cmp -s "$WORK/grid-1/evaluations.csv" "$WORK/grid-file/evaluations.csv" || fail "ddsa-grid.yaml differs from paper-grid.yaml with --set robots.controller=ddsa"

# Physics: the example's physics world (plugins: and the model path pointed here), 60 s, 1 layout.
sed -e "s#^plugins: .*#plugins: [$PLUGIN]#" -e "s#model: ../../models#model: $src/models#" \
  "$PROJECT/ddsa-physics.yaml" >"$WORK/ddsa-physics.yaml"
twice physics evaluations.csv "$FORMICA" evaluate --plugin "$PLUGIN" --world "$WORK/ddsa-physics.yaml" \
  --params "$params" --set evaluation.duration_s=60 --replicates 1 --seed 7
awk -F, 'NR > 1 && $4 != 1 { bad = 1 } END { exit bad }' "$WORK/physics-1/evaluations.csv" || fail "the physics evaluation failed"

# A small evolve of the ring spacing (grid, shortened evaluations), then its best genome evaluated.
twice evolve "generations.csv best.yaml mean.yaml" "$FORMICA" evolve --plugin "$PLUGIN" \
  --world "$src/worlds/paper-grid.yaml" --set robots.controller=ddsa --set evaluation.ticks=1500 \
  --population 6 --generations 2 --evaluations 2 --seed 7
grep -q "^ring_spacing:" "$WORK/evolve-1/best.yaml" || fail "best.yaml has no ring_spacing"
"$FORMICA" evaluate --plugin "$PLUGIN" --world "$src/worlds/paper-grid.yaml" --set robots.controller=ddsa \
  --params "$WORK/evolve-1/best.yaml" --replicates 2 --threads 2 >"$WORK/best.log" 2>&1 || { cat "$WORK/best.log" >&2; fail "evaluate best.yaml"; }

# compare pairs the DDSA with the CPFA and the random walk on the same layouts in one
# command (each parameter file runs its own controller); the DDSA's column is the grid
# run's above, replicate by replicate.
"$FORMICA" compare --plugin "$PLUGIN" --params "$params" --params "$src/worlds/params/paper-evolved.yaml" \
  --params "$src/worlds/params/random-walk.yaml" --worlds "$src/worlds/paper-grid.yaml" --replicates 4 --seed 7 \
  --no-figures --out "$WORK/compare" >"$WORK/compare.log" 2>&1 || { cat "$WORK/compare.log" >&2; fail "compare across controllers"; }
for label in "cpfa:paper-evolved,formica.cpfa,ddsa:ddsa-params" "random_walk:random-walk,formica.random_walk,ddsa:ddsa-params"; do
  grep -q "^paper-grid,$label,4," "$WORK/compare/paired_params.csv" || { cat "$WORK/compare/paired_params.csv" >&2; fail "compare: no pair $label"; }
done
diff <(awk -F, '$1 == "ddsa:ddsa-params" { print $7 }' "$WORK/compare/results.csv") \
     <(awk -F, 'NR > 1 { print $5 }' "$WORK/grid-1/evaluations.csv") >/dev/null || fail "compare's DDSA runs are not evaluate's"
echo "ddsa_check: ok with $FORMICA"
