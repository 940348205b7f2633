#!/usr/bin/env bash
# An installed formica stands alone (issue 35, part 3): `cmake --install` into a fresh
# prefix, then, with the source tree hidden (a private mount namespace lays an empty
# tmpfs over it, where unshare is allowed; else the tree stays and only the checks that
# need no hiding run), every command of the README's tour run by name from another
# folder, a compare with its figure, a trace and its page, and a world of one's own that
# names the shipped model by package://. The installed binary and library hold no path
# of the source tree.
#
#   standalone_check.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$(cd "$2" && pwd)
tmp=$(mktemp -d /tmp/formica-standalone.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "standalone_check: FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log" 2>&1 || { cat "$tmp/install.log" >&2; fail "cmake --install"; }
pymod=$(ls "$tmp/prefix"/lib/python3*/dist-packages/formica/_formica*.so 2>/dev/null || true)
for f in "$tmp/prefix/bin/formica" "$tmp/prefix"/lib*/libformica_core.so $pymod; do
  if grep -a -q -F "$src" "$f"; then
    strings "$f" | grep -F "$src" | head -5 >&2
    fail "$f names the source tree ($src)"
  fi
done
for d in worlds/iant.yaml worlds/params/example.yaml models/iant/iant.urdf scripts/plot_compare.py docs/traces.md; do
  [[ -e $tmp/prefix/share/formica/$d ]] || fail "share/formica/$d was not installed"
done

cat >"$tmp/inner.sh" <<'INNER'
set -euo pipefail
fail() { echo "standalone_check: FAIL: $*" >&2; exit 1; }
F=$PREFIX/bin/formica
mkdir -p "$WORK/elsewhere" && cd "$WORK/elsewhere"
run() {  # NAME ARGS...: the command must succeed
  local name=$1
  shift
  "$F" "$@" >"$name.log" 2>&1 || { cat "$name.log" >&2; fail "formica $*"; }
}
run evaluate evaluate --world paper-grid --params example --replicates 4 --out ev
[[ -s ev/evaluations.csv ]] || fail "evaluate wrote no evaluations.csv"
run evolve evolve --world paper-grid --population 10 --generations 2 --evaluations 2 --out evo
[[ -s evo/mean.yaml ]] || fail "evolve wrote no mean.yaml"
run compare compare --params evo/mean.yaml --worlds iant-physics,iant --replicates 2 --set evaluation.duration_s=40 --out cmp
[[ -s cmp/compare.png ]] || fail "compare drew no figure (its script comes from share/formica/scripts)"
run render render --world iant --params evo/mean.yaml --start 10 --duration 2 --fps 5 --size 320x240 --out iant.mp4
[[ -s iant.mp4 ]] || fail "render wrote no video"
run trace evaluate --world iant --params evo/mean.yaml --replicates 1 --set evaluation.duration_s=30 --trace tr
run view view tr/replicate-0 --out replay.html
[[ -s replay.html ]] || fail "view wrote no page"
run validate validate "$PREFIX/share/formica/worlds/iant.yaml" "$PREFIX/share/formica/worlds/params/example.yaml"
# A world of one's own, here, naming the shipped model by package://.
sed 's#^\( *model: \).*#\1package://iant/iant.urdf#' "$PREFIX/share/formica/worlds/iant.yaml" >mine.yaml
grep -q "package://iant/iant.urdf" mine.yaml || fail "the test's world names no package:// model"
run mine evaluate --world mine.yaml --params example --replicates 1 --set evaluation.duration_s=20
# Names that are no shipped world, or several: exit 2 with what would work.
set +e
"$F" evaluate --world paper --params example >ambiguous.log 2>&1
code=$?
set -e
[[ $code == 2 ]] && grep -q "ambiguous" ambiguous.log && grep -q "paper-grid" ambiguous.log || { cat ambiguous.log >&2; fail "an ambiguous world name"; }
set +e
"$F" evaluate --world no-such-world --params example >unknown.log 2>&1
code=$?
set -e
[[ $code == 2 ]] && grep -q "iant-grid" unknown.log || { cat unknown.log >&2; fail "an unknown world name"; }
# The Python module (docs/python.md), installed beside the rest: the same numbers as the CLI.
if [[ -n $PYMOD ]]; then
  export PYTHONPATH=$(dirname "$(dirname "$PYMOD")")
  py=$(/usr/bin/python3 -c "import formica; print(repr(formica.evaluate('paper-grid', 'example', replicates=4, seed=1).mean))") ||
    fail "import formica from the installed package"
  cli=$("$F" evaluate --world paper-grid --params example --replicates 4 --seed 1 --format json | /usr/bin/python3 -c "import json, sys; print(repr(json.load(sys.stdin)['mean']))")
  [[ $py == "$cli" ]] || fail "the installed Python module's mean ($py) is not the CLI's ($cli)"
fi
echo "standalone_check: the tour ran from $WORK/elsewhere with the installed formica"
INNER

export PREFIX=$tmp/prefix WORK=$tmp PYMOD=$pymod
if unshare -rm true 2>/dev/null; then
  unshare -rm bash -c "mount -t tmpfs tmpfs '$src' && [ -z \"\$(ls -A '$src')\" ] && bash '$tmp/inner.sh'" ||
    fail "the tour with the source tree hidden"
  echo "standalone_check: the source tree ($src) was hidden"
else
  echo "standalone_check: unshare is not permitted here: the source tree was not hidden (the binaries were checked for its path)"
  bash "$tmp/inner.sh"
fi
