#!/usr/bin/env bash
# scripts/performance.sh: its usage and refusals (exit 2, nothing written), then one whole
# run into a temporary file: a table with the build's version and a row per benchmark, each
# holding its bench's figure. Usage: performance_test.sh BUILD_DIR
set -euo pipefail
build=$1
here=$(cd "$(dirname "$0")/../.." && pwd)
script=$here/scripts/performance.sh
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

set +e
"$script" --help 2> "$tmp/help"; rc=$?
set -e
[ "$rc" = 2 ] || fail "--help exits $rc, not 2"
grep -q "scripts/performance.sh \[OUT\]" "$tmp/help" || fail "--help shows no usage"

mkdir "$tmp/empty"
set +e
BUILD=$tmp/empty "$script" "$tmp/out.md" 2> "$tmp/err"; rc=$?
set -e
[ "$rc" = 2 ] || fail "a build without the benches exits $rc, not 2"
grep -q "bin/formica is missing" "$tmp/err" || fail "no reason given: $(cat "$tmp/err")"
[ ! -e "$tmp/out.md" ] || fail "a refused run wrote its table"

set +e
BUILD=$build "$script" /proc/no-such-dir/out.md 2> "$tmp/err"; rc=$?
set -e
[ "$rc" = 2 ] || fail "an unwritable OUT exits $rc, not 2"
grep -q "cannot write" "$tmp/err" || fail "no reason given: $(cat "$tmp/err")"

BUILD=$build "$script" "$tmp/perf.md" 2> "$tmp/log"
version=$("$build/bin/formica" --version)
grep -q "^# Benchmarks: formica $version\$" "$tmp/perf.md" || fail "the table does not name the build $version"
[ "$(grep -c '^| ' "$tmp/perf.md")" = 9 ] || fail "not a header and 8 rows: $(cat "$tmp/perf.md")"
grep -q "ms per evaluation" "$tmp/perf.md" || fail "no grid figure"
grep -q "threads 1: 80000 evaluations" "$tmp/perf.md" || fail "no GA figure"
[ "$(grep -c 'CPU per evaluation' "$tmp/perf.md")" = 4 ] || fail "not four physics figures"
grep -q "frames/s" "$tmp/perf.md" || fail "no render figure"
if grep -q '| |' "$tmp/perf.md"; then fail "a row without its figure: $(cat "$tmp/perf.md")"; fi
ls "$tmp" | grep -q "tmp\." && fail "a temporary file was left"
echo "ok"
