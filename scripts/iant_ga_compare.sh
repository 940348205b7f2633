#!/usr/bin/env bash
# Genomes on the same layouts of one world, in resumable parts: the paired comparison of
# issue 32 (the iAnt GAs' final genomes against the grid-evolved ones, 100 one-hour layouts).
#
#   scripts/iant_ga_compare.sh OUT NAME=PARAMS [NAME=PARAMS ...]
#
# Each genome PARAMS is evaluated on layouts FIRST .. FIRST+LAYOUTS-1 of seed SEED (formica
# evaluate --first-replicate K --replicates PART --seed SEED), PART layouts at a time, every
# genome through a part before the next part begins, so a stop leaves the genomes paired on
# the parts done. Run it again after a stop and it goes on: a part with its summary.json is
# skipped. Outputs: OUT/NAME/part-K/evaluations.csv (a row per layout; a failed evaluation
# has ok = 0 and is left out of every test) and OUT/NAME/part-K/summary.json (evaluate
# --format json). scripts/iant_ga_report.py OUT makes the tables. Environment [defaults]:
#   IANT_WORLD [worlds/iant.yaml], SEED [7], FIRST [0], LAYOUTS [100], PART [10]
#   SETS [robot.old_tags=pass_over]: --set KEY=VALUE words for every evaluation (the iAnt
#     GAs ran with it: searches pass over tags read before, the same fitness for less work)
#   MAX_FAILED [0.1]: evaluate's --max-failed per part (a robot can climb another in a crowd
#     at the nest and flip, about once in a thousand hours)
#   THREADS [0: every core], FORMICA [build/bin/formica, else formica on PATH]
set -euo pipefail
usage() { sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
[ $# -ge 2 ] && [ "${1#-}" = "$1" ] || usage
out=$1
shift
for g in "$@"; do
  case $g in
    [A-Za-z0-9]*=?*) name=${g%%=*}; [[ $name =~ ^[A-Za-z0-9_-]+$ ]] || { echo "iant_ga_compare: bad name '$name' in '$g'" >&2; exit 2; }
      [ -f "${g#*=}" ] || { echo "iant_ga_compare: $name: no parameter file '${g#*=}'" >&2; exit 2; } ;;
    *) echo "iant_ga_compare: '$g' is not NAME=PARAMS" >&2; exit 2 ;;
  esac
done
here=$(cd "$(dirname "$0")/.." && pwd)
formica=${FORMICA:-}
if [ -z "$formica" ]; then
  if [ -x "$here/build/bin/formica" ]; then formica=$here/build/bin/formica; else formica=formica; fi
fi
world=${IANT_WORLD:-$here/worlds/iant.yaml}
seed=${SEED:-7} first=${FIRST:-0} layouts=${LAYOUTS:-100} part=${PART:-10}
for v in "$seed" "$first" "$layouts" "$part"; do
  [[ $v =~ ^[0-9]+$ ]] || { echo "iant_ga_compare: SEED, FIRST, LAYOUTS and PART are whole numbers, not '$v'" >&2; exit 2; }
done
[ "$part" -ge 1 ] && [ "$layouts" -ge 1 ] || { echo "iant_ga_compare: LAYOUTS and PART are at least 1" >&2; exit 2; }
read -r -a set_words <<< "${SETS-robot.old_tags=pass_over}"
sets=()
for s in "${set_words[@]}"; do sets+=(--set "$s"); done

end=$((first + layouts))
parts=$(((layouts + part - 1) / part))
n=0
for ((k = first; k < end; k += part)); do
  n=$((n + 1))
  count=$((end - k < part ? end - k : part))
  for g in "$@"; do
    name=${g%%=*} params=${g#*=}
    dir=$out/$name/part-$k
    [ -f "$dir/summary.json" ] && continue
    mkdir -p "$out/$name"
    printf '%s: part %d of %d, %s on layouts %d-%d\n' "$(date -u +%H:%M:%S)" "$n" "$parts" "$name" "$k" "$((k + count - 1))"
    "$formica" evaluate --world "$world" --params "$params" --replicates "$count" --first-replicate "$k" \
      --seed "$seed" --threads "${THREADS:-0}" "${sets[@]}" --max-failed "${MAX_FAILED:-0.1}" \
      --format json --out "$dir" > "$out/$name/.summary.json.tmp"
    mv "$out/$name/.summary.json.tmp" "$dir/summary.json"
  done
done
printf '%s: done: %s\n' "$(date -u +%H:%M:%S)" "$out"
