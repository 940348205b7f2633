#!/usr/bin/env bash
# Installs a formica build into a temporary prefix, builds an out-of-tree plug-in
# project against the installed package (find_package(formica CONFIG REQUIRED),
# formica_add_plugin) and against the build tree (formica_DIR=<build>), and runs
# a check with each.
#
#   scripts/test_install_plugin.sh BUILD_DIR PROJECT_DIR LIBRARY [CHECK]
#
# BUILD_DIR    a configured and built formica build tree (e.g. build)
# PROJECT_DIR  the plug-in project (its CMakeLists.txt calls formica_add_plugin(LIBRARY ...))
# LIBRARY      the formica_add_plugin target name: the script looks for lib<LIBRARY>.so
# CHECK        a script run twice (default: PROJECT_DIR/check.sh), with
#                FORMICA  the formica to run (installed bin/formica, then BUILD_DIR/bin/formica)
#                PLUGIN   the plug-in library built against that formica
#                PROJECT  PROJECT_DIR,  WORK  a scratch folder of its own
#              it fails the test by exiting non-zero.
# Exit 0 when everything worked. The temporary folder is removed unless KEEP=1.
set -euo pipefail
if [[ $# -lt 3 ]]; then
  sed -n '2,19p' "$0" >&2
  exit 2
fi
build=$(cd "$1" && pwd)
project=$(cd "$2" && pwd)
library=$3
check=${4:-$project/check.sh}
[[ -f $check ]] || { echo "test_install_plugin: no check script $check" >&2; exit 2; }

tmp=$(mktemp -d "${TMPDIR:-/tmp}/formica-install-test.XXXXXX")
[[ ${KEEP:-0} == 1 ]] && echo "test_install_plugin: keeping $tmp" || trap 'rm -rf "$tmp"' EXIT

launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi

step() { echo "== test_install_plugin: $*"; }

step "install $build into $tmp/prefix"
cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log"
prefix=$tmp/prefix
for f in bin/formica lib/libformica_core.so lib/cmake/formica/formicaConfig.cmake \
         lib/cmake/formica/formicaConfigVersion.cmake include/formica/core/plugin_api.h; do
  [[ -e $prefix/$f ]] || { echo "test_install_plugin: $f was not installed" >&2; exit 1; }
done
# Only the plug-in headers of src/core: nothing of the engines, Bullet or OSMesa.
if extra=$(find "$prefix/include" -type f ! -path "$prefix/include/formica/core/*" | head -1) && [[ -n $extra ]]; then
  echo "test_install_plugin: installed a header outside include/formica/core: $extra" >&2
  exit 1
fi

# $1: a name, $2...: how the project finds formica.
build_and_check() {
  local name=$1 formica=$2
  shift 2
  step "$name: configure and build $project"
  cmake -S "$project" -B "$tmp/$name-build" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" "$@" >"$tmp/$name-configure.log" ||
    { cat "$tmp/$name-configure.log" >&2; exit 1; }
  cmake --build "$tmp/$name-build" -j2 >"$tmp/$name-build.log" || { cat "$tmp/$name-build.log" >&2; exit 1; }
  local plugin
  plugin=$(find "$tmp/$name-build" -name "lib$library.so" -print -quit)
  [[ -n $plugin ]] || { echo "test_install_plugin: lib$library.so not built" >&2; exit 1; }
  step "$name: $check with $formica"
  mkdir -p "$tmp/$name-work"
  FORMICA=$formica PLUGIN=$plugin PROJECT=$project WORK=$tmp/$name-work bash "$check"
}

# Installed: the prefix alone (the installed formica finds its library through its RPATH).
build_and_check installed "$prefix/bin/formica" -DCMAKE_PREFIX_PATH="$prefix"
# Uninstalled: the build tree's own package, named by formica_DIR; CMAKE_PREFIX_PATH finds it too.
build_and_check build-tree "$build/bin/formica" -Dformica_DIR="$build"
step "build-tree: CMAKE_PREFIX_PATH=$build finds the build tree's package"
cmake -S "$project" -B "$tmp/prefix-path-build" -DCMAKE_PREFIX_PATH="$build" "${launcher[@]}" >"$tmp/prefix-path.log" ||
  { cat "$tmp/prefix-path.log" >&2; exit 1; }
grep -qxE "formica_DIR:PATH=$build(/.*)?" "$tmp/prefix-path-build/CMakeCache.txt" ||
  { echo "test_install_plugin: CMAKE_PREFIX_PATH=$build found another formica:" >&2
    grep formica_DIR "$tmp/prefix-path-build/CMakeCache.txt" >&2; exit 1; }
step "ok"
