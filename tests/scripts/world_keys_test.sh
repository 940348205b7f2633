#!/usr/bin/env bash
# Tests that docs/world-keys.md is what formica prints from the keys' declarations
# (`formica plugins --format markdown`, src/core/schema.h): a key added, changed or removed in
# the code without regenerating the reference fails here. And that worlds/README.md and
# docs/experiments.md describe no key by hand (the first links the reference).
#   tests/scripts/world_keys_test.sh FORMICA
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
formica=$1
fail() { echo "FAIL: $*" >&2; exit 1; }
out=$(mktemp "${TMPDIR:-/tmp}/formica-world-keys.XXXXXX")
trap 'rm -f "$out"' EXIT

"$formica" plugins --format markdown > "$out"
if ! diff -u "$here/docs/world-keys.md" "$out"; then
  fail "docs/world-keys.md differs from the declarations; regenerate it: formica plugins --format markdown > docs/world-keys.md"
fi
# Each declared key is in it once (a table row each).
for key in arena.cells physics.profile sensing.camera.whole_tags grid.tick_s errors.travel.slope ga.optimizer quick.population; do
  [ "$(grep -c "^| \`$key\` |" "$out")" -eq 1 ] || fail "$key is not one row of the reference"
done
grep -q "world-keys.md" "$here/worlds/README.md" || fail "worlds/README.md does not link docs/world-keys.md"
! grep -q "^| key | type | unit | default | meaning |" "$here/worlds/README.md" || fail "worlds/README.md still has a hand-written key table"
! grep -q "^| key | default | meaning |" "$here/docs/experiments.md" || fail "docs/experiments.md still has a hand-written key table"
# The filter and the format together: only the matching keys.
"$formica" plugins --format markdown --match camera. > "$out"
grep -q "^| \`sensing.camera.rate_hz\` |" "$out" || fail "--match camera. lost sensing.camera.rate_hz"
! grep -q "^| \`arena.cells\` |" "$out" || fail "--match camera. kept arena.cells"
echo "world_keys_test: ok"
