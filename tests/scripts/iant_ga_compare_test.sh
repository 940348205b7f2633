#!/usr/bin/env bash
# Tests scripts/iant_ga_compare.sh and scripts/iant_ga_report.py on the paper grid (5 layouts
# in parts of 2, two genomes): the parts together are the layouts one evaluate run gives (the
# same seeds, so the genomes are paired); a second run skips every part done, and a part whose
# summary is missing (a run killed inside it) is run again to the same rows; the report's
# layouts.csv holds each genome's collected by layout, and its paired.csv the paired t of
# SciPy's ttest_rel on them; a failed evaluation (ok = 0) drops its layout from the tests; bad
# arguments exit 2.
#   tests/scripts/iant_ga_compare_test.sh FORMICA PYTHON
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
formica=$1 python=$2
out=$(mktemp -d "${TMPDIR:-/tmp}/formica-iant-ga-compare.XXXXXX")
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
world=$here/worlds/paper-grid.yaml
p1=$here/worlds/params/example.yaml p2=$here/worlds/params/paper-evolved.yaml
compare() { FORMICA=$formica IANT_WORLD=$world SETS="" LAYOUTS=${LAYOUTS:-5} PART=2 THREADS=2 "$here/scripts/iant_ga_compare.sh" "$@"; }

compare "$out/c" x="$p1" y="$p2" > "$out/log1" || { cat "$out/log1"; fail "the first run"; }
[ "$(grep -c ': part ' "$out/log1")" -eq 6 ] || { cat "$out/log1"; fail "not 3 parts for each of 2 genomes"; }
for k in 0 2 4; do
  for g in x y; do [ -f "$out/c/$g/part-$k/summary.json" ] || fail "no $g/part-$k/summary.json"; done
done
# The parts are the layouts of one run with the same seed.
column() { "$python" -c "
import csv, glob, sys
rows = {}
for t in sorted(glob.glob(sys.argv[1] + '/part-*/evaluations.csv')) or [sys.argv[1] + '/evaluations.csv']:
    for r in csv.DictReader(open(t)):
        rows[int(r['replicate'])] = r['collected']
print(' '.join(rows[i] for i in sorted(rows)))" "$1"; }
"$formica" evaluate --world "$world" --params "$p1" --replicates 5 --seed 7 --out "$out/whole" > /dev/null
[ "$(column "$out/c/x")" = "$(column "$out/whole")" ] || fail "the parts are not the layouts of one run: $(column "$out/c/x") against $(column "$out/whole")"

# Resuming: nothing to do, then one part again.
compare "$out/c" x="$p1" y="$p2" > "$out/log2"
! grep -q ': part ' "$out/log2" || { cat "$out/log2"; fail "a finished part ran again"; }
before=$(column "$out/c/y")
rm "$out/c/y/part-2/summary.json"
compare "$out/c" x="$p1" y="$p2" > "$out/log3"
[ "$(grep -c ': part ' "$out/log3")" -eq 1 ] && grep -q 'y on layouts 2-3' "$out/log3" || { cat "$out/log3"; fail "the part without its summary was not the one run again"; }
[ "$(column "$out/c/y")" = "$before" ] || fail "the part run again gave other rows"

# The report: layouts.csv, and paired.csv against SciPy on the layouts both completed.
"$python" "$here/scripts/iant_ga_report.py" "$out/c" --versus x --tables "$out/t" > "$out/report.md" ||
  { cat "$out/report.md"; fail "the report"; }
grep -q '^| y | x | 5 |' "$out/report.md" || { cat "$out/report.md"; fail "no paired row of y against x on 5 layouts"; }
"$python" - "$out/t" "$out/c" <<'EOF' || fail "the report's tables"
import csv, sys, scipy.stats
tables, runs = sys.argv[1], sys.argv[2]
layouts = list(csv.DictReader(open(tables + "/layouts.csv")))
assert [int(r["layout"]) for r in layouts] == [0, 1, 2, 3, 4], layouts
x = [float(r["x"]) for r in layouts]
y = [float(r["y"]) for r in layouts]
(row,) = list(csv.DictReader(open(tables + "/paired.csv")))
assert (row["genome"], row["against"], row["n"], row["dof"]) == ("y", "x", "5", "4"), row
ref = scipy.stats.ttest_rel(y, x)
assert abs(float(row["t"]) - ref.statistic) < 1e-12 and abs(float(row["p"]) - ref.pvalue) < 1e-12, (row, ref)
assert abs(float(row["difference"]) - (sum(y) - sum(x)) / 5) < 1e-12, row
# A failed evaluation leaves its layout out: mark y's layout 3 failed.
path = runs + "/y/part-2/evaluations.csv"
rows = list(csv.DictReader(open(path)))
for r in rows:
    if r["replicate"] == "3":
        r["ok"] = "0"
with open(path, "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)
EOF
"$python" "$here/scripts/iant_ga_report.py" "$out/c" --versus x --tables "$out/t" > "$out/report2.md"
grep -q '^| y | x | 4 |' "$out/report2.md" || { cat "$out/report2.md"; fail "the failed layout was not left out"; }
grep -q '^3,[0-9.]*,$' "$out/t/layouts.csv" || { cat "$out/t/layouts.csv"; fail "the failed layout's cell is not empty"; }

# Bad arguments: exit 2 with a message.
for bad in "x" "x=/no/such/file" "=$p1" "a b=$p1"; do
  set +e; compare "$out/bad" "$bad" > /dev/null 2> "$out/err"; rc=$?; set -e
  [ "$rc" -eq 2 ] && [ -s "$out/err" ] || fail "'$bad' gave exit $rc: $(cat "$out/err")"
done
set +e; LAYOUTS=x compare "$out/bad" x="$p1" > /dev/null 2> "$out/err"; rc=$?
"$python" "$here/scripts/iant_ga_report.py" "$out/c" --versus z > /dev/null 2> "$out/err2"; rc2=$?; set -e
[ "$rc" -eq 2 ] || fail "LAYOUTS=x gave exit $rc"
[ "$rc2" -eq 2 ] && grep -q "no such genome" "$out/err2" || fail "the report took an unknown --versus"
echo "iant_ga_compare_test: ok"
