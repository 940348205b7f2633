#!/usr/bin/env bash
# Runs formica's benchmarks and writes their figures as one table, with the build and the
# machine they ran on (docs/performance.md explains each):
#
#   scripts/performance.sh [OUT]      # OUT defaults to docs/results/performance.md
#
# About two minutes on 2 cores after the build (scripts/setup builds the benches). The
# figures are CPU times where a row says so; anything else running beside it slows them,
# so the table records the load average at the start. Environment: BUILD [build].
set -euo pipefail
if [ $# -gt 1 ] || [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then
  sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
bin=${BUILD:-build}/bin
out=${1:-docs/results/performance.md}
for b in formica grid_distributions evolve_bench physics_bench render_bench; do
  if [ ! -x "$bin/$b" ]; then
    echo "scripts/performance.sh: $bin/$b is missing: build first (scripts/setup)" >&2
    exit 2
  fi
done
outdir=$(dirname "$out")
if ! mkdir -p "$outdir" 2>/dev/null || [ ! -w "$outdir" ]; then
  echo "scripts/performance.sh: cannot write to $outdir" >&2
  exit 2
fi

rows=()
# row WHAT COMMAND...: runs the command, keeps the lines its FILTER (an awk pattern in
# $filter) selects, and adds the row.
row() {
  local what=$1
  shift
  echo "== $what" >&2
  local text
  text=$("$@" 2>&1 | awk "$filter" | sed 's/^ *//' | paste -sd ';' - | sed 's/;/; /g')
  rows+=("| $what | $text | \`$*\` |")
}

load=$(cut -d' ' -f1-3 /proc/loadavg)
filter='/ms per evaluation/'
row "one grid evaluation (6 robots, 6,750 ticks, the example genome), one core, 2,000 in a row" \
  "$bin/grid_distributions" --time 2000
filter='/^threads/'
row "the study-size GA (100 teams x 100 generations x 8 layouts), 1 thread and every core" "$bin/evolve_bench"
filter='/CPU per evaluation|camera \(part|collected/'
row "one physics evaluation of worlds/paper-physics.yaml as shipped (1,800 s), seed 1, one core" \
  "$bin/physics_bench" --world worlds/paper-physics.yaml --no-scale --seed 1
row "the same with cameras, worlds/paper-physics-camera.yaml as shipped" \
  "$bin/physics_bench" --world worlds/paper-physics-camera.yaml --no-scale --seed 1
row "one hour of worlds/iant.yaml as shipped (352 x 288 camera, blur, defocus, noise, dead reckoning), seed 1, one core" \
  "$bin/physics_bench" --world worlds/iant.yaml --no-scale --duration 3600 --seed 1
row "the same with robot.old_tags: pass_over (what a GA's evaluation runs: the same fitness)" \
  "$bin/physics_bench" --world worlds/iant.yaml --no-scale --duration 3600 --seed 1 --set robot.old_tags=pass_over
filter='/snapshot \+ render/'
row "one down-camera frame, 160 x 120 grey, read back included, one core" "$bin/render_bench" --camera --frames 2000
filter='/frames\/s/'
row "overview video frames, 1280 x 720 with H.264 encoding, one core" "$bin/render_bench" --overview --frames 300

version=$("$bin/formica" --version)
cpu=$(lscpu 2>/dev/null | awk -F: '/Model name/ {gsub(/^ +/, "", $2); print $2; exit}')
mem=$(awk '/MemTotal/ {printf "%.0f GiB", $2 / 1048576}' /proc/meminfo)
tmp=$(mktemp "$out.tmp.XXXXXX")
{
  echo "# Benchmarks: formica $version"
  echo
  echo "Written by \`scripts/performance.sh\` on $(date -u +%Y-%m-%d) at $(date -u +%H:%M) UTC: $(nproc) cores ($cpu), $mem,"
  echo "load average $load at the start. Each figure is the bench's own line; what each measures:"
  echo "[../performance.md](../performance.md)."
  echo
  echo "| what | figure | command |"
  echo "|---|---|---|"
  printf '%s\n' "${rows[@]}"
} > "$tmp"
mv "$tmp" "$out"
echo "wrote $out" >&2
