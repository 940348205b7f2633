#!/usr/bin/env bash
# Evaluations per second of `formica evolve` in a physics world on 1 thread,
# 2 threads and `mpirun -np 2 ... --mpi`, with the same seed, and whether the
# three runs wrote identical generations.csv (they must).
#
#   bench/physics_evolve.sh [world] [population] [generations] [evaluations]
#
# Defaults: worlds/paper-physics.yaml, 4 teams x 2 generations x 2 evaluations
# (16 full 30-minute evaluations per run; about 5 minutes in all on 2 cores).
# Needs the build (scripts/setup). As root, OpenMPI needs the two variables below.
set -euo pipefail
cd "$(dirname "$0")/.."
world=${1:-worlds/paper-physics.yaml}
population=${2:-4}
generations=${3:-2}
evaluations=${4:-2}
formica=build/bin/formica
out=$(mktemp -d "${TMPDIR:-/tmp}/formica-physics-evolve.XXXXXX")
trap 'rm -rf "$out"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

args=(evolve --world "$world" --population "$population" --generations "$generations"
      --evaluations "$evaluations" --seed 7)
total=$((population * generations * evaluations))
echo "world $world: $population teams x $generations generations x $evaluations evaluations = $total evaluations per run"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"

run() {  # name, command...
  local name=$1
  shift
  local t0 t1
  t0=$(date +%s.%N)
  "$@" --out "$out/$name" >"$out/$name.log" 2>&1 || { cat "$out/$name.log"; exit 1; }
  t1=$(date +%s.%N)
  awk -v n="$name" -v t="$total" -v a="$t0" -v b="$t1" \
    'BEGIN { s = b - a; printf "%-10s %7.1f s wall  %6.3f evaluations/s\n", n, s, t / s }'
}
run threads-1 "$formica" "${args[@]}" --threads 1
run threads-2 "$formica" "${args[@]}" --threads 2
run mpi-np-2 mpirun -np 2 "$formica" "${args[@]}" --mpi

same=yes
for r in threads-2 mpi-np-2; do cmp -s "$out/threads-1/generations.csv" "$out/$r/generations.csv" || same=no; done
echo "identical generations.csv across the three runs: $same"
[ "$same" = yes ]
