#!/usr/bin/env bash
# The study's plan with the iAnt world standing in for the robots (issue 17; docs/reality-gap.md
# "The swap in the iAnt world"):
#   1. evolve with the study's GA in the three grid stand-ins (worlds/experiments/iant-swap.yaml:
#      (a) error-free, (b) the lab's measured errors, (c) calibrated from worlds/iant.yaml), with
#      the grid's own swap (its prediction);
#   2. (d) evolve in worlds/iant.yaml itself, if D_POP > 0 (a GA of D_POP x D_GEN x D_EVALS);
#      with D_SEEDED=1 also (e), the same GA with (a), (b) and (c)'s genomes in the first three
#      places of its first population (evolve --initial; every other draw as (d)'s);
#   3. the swap in worlds/iant.yaml: each condition's genome (and (d)'s) on SWAP_LAYOUTS paired
#      layouts (the same seeds for every genome; SWAP_SET overrides its keys), in parts of
#      SWAP_PART layouts, so that a longer swap later adds layouts to a shorter one;
#   4. the rank test: every replicate's final mean and final best genome, with the shipped
#      parameter files (and with (d), every generation's best and mean genome of its GA), in
#      each grid (GRID_LAYOUTS layouts) and in the iAnt world (RANK_LAYOUTS layouts; RANK_SET
#      overrides its keys, e.g. "sensing.detector=footprint");
#   5. the tables (scripts/iant_swap_report.py).
# Every step skips what its output already holds, so a killed run goes on where it stopped.
#   scripts/iant_swap.sh [OUT]     (default runs/iant-swap; FORMICA_BIN names another binary;
#   QUICK=1 runs step 1 at the experiment file's quick: budget, as tests/scripts/iant_swap_test.sh does)
# The study's size for (d) and the swap, on a cluster (a 100 x 100 x 8 GA is 80,000 hour-long
# evaluations of 20-150 s CPU each, about 76 s with grid-evolved genomes: some 1,700 CPU-hours):
#   mpirun -np 512 formica evolve --world worlds/iant.yaml --population 100 --generations 100 \
#     --evaluations 8 --seed 1 --mpi --out runs/iant-ga
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-runs/iant-swap}
bin=${FORMICA_BIN:-build/bin/formica}
threads=${THREADS:-0}
swap_layouts=${SWAP_LAYOUTS:-100}
swap_part=${SWAP_PART:-10}
grid_layouts=${GRID_LAYOUTS:-100}
rank_layouts=${RANK_LAYOUTS:-10}
rank_set=${RANK_SET:-}
swap_set=${SWAP_SET:-}
d_pop=${D_POP:-0}
d_gen=${D_GEN:-0}
d_evals=${D_EVALS:-1}
d_seeded=${D_SEEDED:-0}
quick=()
[ "${QUICK:-0}" = 1 ] && quick=(--quick)
# Debian's python3 (with python3-matplotlib) where it exists, for the figures.
python=python3
[ -x /usr/bin/python3 ] && python=/usr/bin/python3
mkdir -p "$out"
log="$out/wall.txt"
stamp() { echo "$(date -u +%FT%TZ) $*" | tee -a "$log"; }

# 1. The GAs in the grid stand-ins and the grid's swap.
if [ ! -f "$out/grid/tables/swap_all.csv" ]; then
  stamp "grid GAs: start"
  $bin experiment worlds/experiments/iant-swap.yaml "${quick[@]}" --threads "$threads" --out "$out/grid" --resume
  stamp "grid GAs: done"
fi

# 2. (d): the GA in the iAnt world.
# A GA in folder $1 is done when its table holds every generation (mean.yaml is written after each one).
ga_done() { [ -f "$1/generations.csv" ] && [ "$(($(wc -l < "$1/generations.csv") - 1))" -ge "$d_gen" ]; }
genomes=(a:"$out/grid/genomes/no-error.yaml" b:"$out/grid/genomes/measured.yaml" c:"$out/grid/genomes/calibrated.yaml")
if [ "$d_pop" -gt 0 ]; then
  if ! ga_done "$out/iant-ga"; then
    stamp "(d) GA in worlds/iant.yaml: population $d_pop, generations $d_gen, evaluations $d_evals: start"
    $bin evolve --world worlds/iant.yaml --population "$d_pop" --generations "$d_gen" --evaluations "$d_evals" \
      --seed 1 --threads "$threads" --out "$out/iant-ga" --resume
    stamp "(d) GA: done"
  fi
  genomes+=(d:"$out/iant-ga/mean.yaml")
fi
if [ "$d_pop" -gt 0 ] && [ "$d_seeded" = 1 ]; then
  if ! ga_done "$out/iant-ga-seeded"; then
    stamp "(e) GA in worlds/iant.yaml from (a), (b) and (c): population $d_pop, generations $d_gen, evaluations $d_evals: start"
    $bin evolve --world worlds/iant.yaml --population "$d_pop" --generations "$d_gen" --evaluations "$d_evals" \
      --seed 1 --threads "$threads" --initial "${genomes[0]#*:}" "${genomes[1]#*:}" "${genomes[2]#*:}" \
      --out "$out/iant-ga-seeded" --resume
    stamp "(e) GA: done"
  fi
  genomes+=(e:"$out/iant-ga-seeded/mean.yaml")
fi

# 3. The swap in worlds/iant.yaml: paired layouts (seed 7 for every genome), run in parts of
#    SWAP_PART layouts (evaluate --first-replicate), every genome through one part before any
#    starts the next, so a stopped run leaves all genomes on the same layouts; a part is skipped
#    when the genome's folder (its evaluations.csv, or a part's) already holds all its replicates.
mkdir -p "$out/iant"
swap_args=()
for s in $swap_set; do swap_args+=(--set "$s"); done
held() {  # held FOLDER FIRST END: how many of replicates FIRST..END-1 the folder's tables hold
  { cat "$1"/evaluations.csv "$1"/*/evaluations.csv 2>/dev/null || true; } |
    awk -F, -v a="$2" -v b="$3" '$1 ~ /^[0-9]+$/ && $1 >= a && $1 < b { s[$1] = 1 } END { print length(s) }'
}
for ((first = 0; first < swap_layouts; first += swap_part)); do
  n=$((swap_layouts - first < swap_part ? swap_layouts - first : swap_part))
  for g in "${genomes[@]}"; do
    name=${g%%:*}
    file=${g#*:}
    dir="$out/iant/$name"
    [ "$(held "$dir" "$first" $((first + n)))" -eq "$n" ] && continue
    part="$dir/part-$first"
    stamp "swap in worlds/iant.yaml ${swap_set:+($swap_set) }: genome $name ($file), layouts $first-$((first + n - 1)): start"
    $bin evaluate --world worlds/iant.yaml --params "$file" --replicates "$n" --first-replicate "$first" --seed 7 \
      --threads "$threads" --format json "${swap_args[@]}" --out "$part" > "$dir.part.json.tmp"
    mv "$dir.part.json.tmp" "$part/summary.json"
    stamp "swap: genome $name, layouts $first-$((first + n - 1)) done"
  done
done

# 4. The rank test: the genomes, each in every grid and in the iAnt world.
mkdir -p "$out/rank"
list="$out/rank/genomes.txt"
: > "$list.tmp"
for f in "$out"/grid/runs/*/rep*/mean.yaml "$out"/grid/runs/*/rep*/best.yaml worlds/params/paper-evolved.yaml \
  worlds/params/example.yaml; do
  echo "$f" >> "$list.tmp"
done
# With (d): every generation's best and mean genome of its GA (scripts/generation_genomes.py),
# genomes of every level of skill, after the others (so that their numbers stay).
if [ "$d_pop" -gt 0 ]; then
  $python scripts/generation_genomes.py "$out/iant-ga/generations.csv" "$out/rank/d-genomes" >> "$list.tmp"
fi
mv "$list.tmp" "$list"
rank_args=()
for s in $rank_set; do rank_args+=(--set "$s"); done
i=0
while read -r f; do
  i=$((i + 1))
  for w in iant-grid iant-grid-measured iant-grid-calibrated; do
    o="$out/rank/$i.$w.json"
    [ -f "$o" ] || { $bin evaluate --world "worlds/$w.yaml" --params "$f" --replicates "$grid_layouts" --seed 11 \
      --threads "$threads" --format json > "$o.tmp" && mv "$o.tmp" "$o"; }
  done
  o="$out/rank/$i.iant.json"
  if [ ! -f "$o" ]; then
    stamp "rank: genome $i ($f) in worlds/iant.yaml ${rank_set:+($rank_set) }on $rank_layouts layouts"
    $bin evaluate --world worlds/iant.yaml --params "$f" --replicates "$rank_layouts" --seed 11 \
      --threads "$threads" --format json "${rank_args[@]}" > "$o.tmp" && mv "$o.tmp" "$o"
  fi
done < "$list"
stamp "rank: done"

# 5. The tables and figures.
$python scripts/iant_swap_report.py "$out" --figures | tee "$out/report.md"
