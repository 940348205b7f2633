#!/usr/bin/env bash
# Tests scripts/error_structure.py on 3 layouts of the grid rows (the iAnt world's row left
# out): its table has the four grid rows; the error-free grid has no error of any kind and is
# the reference of the paired column; the lab's lines drawn afresh err as much on a return as
# on a recruit, where each robot's constant bias is undone on a return (rms under 10 cm at
# 3-4 m, against a recruit's of some 90 cm: far apart on any 3 layouts); a bad --bias is refused.
#   tests/scripts/error_structure_test.sh FORMICA PYTHON
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
formica=$1 python=$2
out=$(mktemp -d "${TMPDIR:-/tmp}/formica-error-structure.XXXXXX")
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
"$python" "$here/scripts/error_structure.py" "$out/e" --formica "$formica" --replicates 3 --iant-replicates 0 \
  --threads 2 > "$out/table.md" 2> "$out/log" || { cat "$out/log"; fail "the script failed"; }
[ "$(grep -c '^| iAnt grid\|^| the same bias' "$out/table.md")" -eq 4 ] || { cat "$out/table.md"; fail "not the four grid rows"; }
"$python" - "$out/e/error-structure.csv" <<'PY' || fail "the table"
import csv, sys
rows = {r["row"]: r for r in csv.DictReader(open(sys.argv[1]))}
assert list(rows) == ["grid-none", "grid-measured", "grid-bias", "grid-bias-travel"], list(rows)
none = rows["grid-none"]
assert none["n"] == "3" and float(none["vs_none_percent"]) == 0, none
for k in ("loc_sd_x_3m", "return_rms_3m", "recruit_rms_3m"):
    assert float(none[k]) == 0, (k, none[k])
m, b = rows["grid-measured"], rows["grid-bias"]
assert 0.5 < float(m["return_rms_3m"]) / float(m["recruit_rms_3m"]) < 2, m
assert float(b["return_rms_3m"]) < 0.1 < 0.5 < float(b["recruit_rms_3m"]), b
assert float(b["return_n_3m"]) > 10 and float(b["recruit_n_3m"]) > 10, b
PY
set +e
"$python" "$here/scripts/error_structure.py" "$out/bad" --formica "$formica" --bias 0.1 > /dev/null 2> "$out/err"; rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "is not SCALE_SD,HEADING_DEG" "$out/err" || fail "--bias 0.1 gave exit $rc: $(cat "$out/err")"
echo "error_structure_test: ok"
