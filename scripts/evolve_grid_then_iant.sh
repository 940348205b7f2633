#!/usr/bin/env bash
# Grid first, the iAnt world after: one resumable route (issue 32). A GA in a cheap grid
# world, then a GA in the high-fidelity world whose first population starts from the grid
# GA's final mean and best genomes (evolve --initial), the rest drawn as usual.
#
#   scripts/evolve_grid_then_iant.sh OUT
#
# Run it again after a stop (Ctrl-C, kill -9, a lost machine) and it goes on where it
# stopped: a finished stage is skipped, an unfinished one resumes from its checkpoint
# (evolve --resume), so the files are those of an uninterrupted run. Each stage shows
# evolve's own progress. Environment (defaults in brackets):
#   GRID_WORLD [worlds/iant-grid-calibrated.yaml], GRID_POP [100], GRID_GEN [100], GRID_EVALS [8]
#   IANT_WORLD [worlds/iant.yaml], IANT_POP [25], IANT_GEN [40], IANT_EVALS [2]
#   IANT_MAX_FAILED [0.1]: the iAnt stage's evolve --max-failed (a random team can crowd the
#     nest until a robot climbs another and flips, about 1 in 50 half-hours in a first
#     generation; such an evaluation is reported and never scored)
#   SEED [1], THREADS [0: every core], FORMICA [build/bin/formica, else formica on PATH]
#   IANT_SETS [robot.old_tags=pass_over]: --set KEY=VALUE words for the iAnt stage (e.g. a
#     shorter evaluation). The default has searches pass over tags read before undecoded:
#     the same fitness for about a quarter less work (docs/evolve.md).
# Outputs: OUT/grid and OUT/iant, each an evolve output folder (docs/evolve.md).
set -euo pipefail
if [ $# -ne 1 ] || [ "${1#-}" != "$1" ]; then
  sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
out=$1
here=$(cd "$(dirname "$0")/.." && pwd)
formica=${FORMICA:-}
if [ -z "$formica" ]; then
  if [ -x "$here/build/bin/formica" ]; then formica=$here/build/bin/formica; else formica=formica; fi
fi
grid_world=${GRID_WORLD:-$here/worlds/iant-grid-calibrated.yaml}
iant_world=${IANT_WORLD:-$here/worlds/iant.yaml}
seed=${SEED:-1}
threads=${THREADS:-0}
read -r -a iant_sets <<< "${IANT_SETS-robot.old_tags=pass_over}"

# Whether an evolve folder holds every generation asked for (mean.yaml is written after
# each generation, so only the table's length says a run ended).
done_with() { [ -f "$1/generations.csv" ] && [ "$(($(wc -l < "$1/generations.csv") - 1))" -ge "$2" ]; }
stage() { printf '%s: %s\n' "$(date -u +%H:%M:%S)" "$*"; }

mkdir -p "$out"
grid_gen=${GRID_GEN:-100}
if done_with "$out/grid" "$grid_gen"; then
  stage "grid GA in $grid_world: done before"
else
  stage "grid GA in $grid_world: ${GRID_POP:-100} teams x $grid_gen generations x ${GRID_EVALS:-8} evaluations"
  "$formica" evolve --world "$grid_world" --population "${GRID_POP:-100}" --generations "$grid_gen" \
    --evaluations "${GRID_EVALS:-8}" --seed "$seed" --threads "$threads" --out "$out/grid" --resume
fi

iant_gen=${IANT_GEN:-40}
sets=()
for s in "${iant_sets[@]}"; do sets+=(--set "$s"); done
if done_with "$out/iant" "$iant_gen"; then
  stage "iAnt GA in $iant_world: done before"
else
  stage "iAnt GA in $iant_world from the grid's mean and best genomes: ${IANT_POP:-25} teams x $iant_gen generations x ${IANT_EVALS:-2} evaluations"
  "$formica" evolve --world "$iant_world" --population "${IANT_POP:-25}" --generations "$iant_gen" \
    --evaluations "${IANT_EVALS:-2}" --seed "$seed" --threads "$threads" "${sets[@]}" --max-failed "${IANT_MAX_FAILED:-0.1}" \
    --initial "$out/grid/mean.yaml" "$out/grid/best.yaml" --out "$out/iant" --resume
fi
stage "done: $out/iant/mean.yaml (the final mean genome), $out/iant/generations.csv (the convergence curve)"
