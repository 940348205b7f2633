#!/bin/bash
# Physics configurations against the reference on paired seeds (issue 16): the same
# replicates (layouts and behaviour seeds) of worlds/paper-physics.yaml in the reference
# (robots on the floor's box at 60 Hz, 10 solver iterations) and in each configuration named,
# then per-seed paired differences of resources collected and the emergent errors with
# 95% intervals, and the CPU per evaluation of each. The reference is named key by key,
# so that a world whose file chooses another profile is held against it all the same.
#
#   bench/physics_fidelity.sh [REPLICATES] [DURATION_S]      (default 30 and 1800)
# Environment: FORMICA_BIN (default build/bin/formica), THREADS (default 2),
# OUT (default /tmp/formica-fidelity), WORLD (default worlds/paper-physics.yaml),
# CONFIGS: space-separated NAME=key=value,key=value,... (default: the plane floor alone,
# the fast configuration (surface wheels, the plane, 30 Hz) and its 20 Hz variant;
# docs/physics-world.md "Speed").
set -euo pipefail
cd "$(dirname "$0")/.."
reps=${1:-30}
dur=${2:-1800}
bin=${FORMICA_BIN:-build/bin/formica}
threads=${THREADS:-2}
out=${OUT:-/tmp/formica-fidelity}
world=${WORLD:-worlds/paper-physics.yaml}
ref="physics.profile=reference,physics.wheels=hinged,physics.robot_floor=box,physics.time_step_s=0.016666666666666666,physics.solver_iterations=10"
surface="physics.wheels=surface,physics.robot_floor=plane"
configs=${CONFIGS:-"plane=physics.profile=reference,physics.robot_floor=plane fast=physics.profile=fast fast20=$surface,physics.time_step_s=0.05,physics.contact_erp=0.8"}
mkdir -p "$out"
run() {  # NAME SETS
  local name=$1 sets=$2 args=()
  IFS=, read -ra kv <<< "$sets"
  for s in "${kv[@]}"; do args+=(--set "$s"); done
  if [ ! -s "$out/$name/evaluations.csv" ]; then
    /usr/bin/time -f "%U %S" -o "$out/$name.cpu" "$bin" evaluate --world "$world" --params worlds/params/paper-evolved.yaml --replicates "$reps" --seed 1 \
      --threads "$threads" --max-failed 1 --set "evaluation.duration_s=$dur" "${args[@]}" --out "$out/$name.tmp" > /dev/null
    rm -rf "$out/$name" && mv "$out/$name.tmp" "$out/$name" && mv "$out/$name.cpu" "$out/$name/cpu.txt"
    echo "$sets" > "$out/$name/sets.txt"
  fi
}
run reference "$ref"
names=()
for c in $configs; do
  run "${c%%=*}" "${c#*=}"
  names+=("${c%%=*}")
done
exec /usr/bin/python3 bench/physics_fidelity.py "$out" reference "${names[@]}"
