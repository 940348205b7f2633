#!/usr/bin/env bash
# scripts/plot_experiment.py writes the report before any figure, so a figure that fails
# (here: matplotlib missing) costs the figures only: the report is written, each failed
# figure is named, exit 1; with matplotlib, report and figures, exit 0.
# Usage: plot_experiment_test.sh FORMICA
set -euo pipefail
formica=$1
here=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
# The interpreter formica runs its scripts with: Debian's, with python3-matplotlib.
python=python3
[ -x /usr/bin/python3 ] && python=/usr/bin/python3
"$formica" experiment "$here/worlds/experiments/paper.yaml" --quick --no-figures --out "$tmp/x" > /dev/null
[ ! -e "$tmp/x/report.md" ] || fail "--no-figures wrote a report"
set +e
"$python" -c "
import sys, runpy
sys.modules['matplotlib'] = None  # as if python3-matplotlib were not installed
sys.argv = ['plot_experiment.py', '$tmp/x']
runpy.run_path('$here/scripts/plot_experiment.py', run_name='__main__')" 2> "$tmp/err"
rc=$?
set -e
[ "$rc" = 1 ] || fail "exit $rc without matplotlib, not 1"
[ -s "$tmp/x/report.md" ] || fail "no report without matplotlib"
grep -q "the report is written; these figures failed" "$tmp/err" || fail "the failure is not said: $(cat "$tmp/err")"
grep -q "swap.png: matplotlib is missing" "$tmp/err" || fail "the failed figures are not named"
"$python" "$here/scripts/plot_experiment.py" "$tmp/x"
[ -s "$tmp/x/figures/swap.png" ] || fail "no figure with matplotlib"
echo ok
