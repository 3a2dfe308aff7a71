#!/bin/bash
# ctest install_package: installs the build into a prefix under the build directory,
# checks what landed there, then configures, builds and runs tests/install/outside
# (find_package(fibreperm), links fibreperm::couple) against that prefix only.
#   install_package.sh BUILD_DIR SOURCE_DIR CMAKE MPIEXEC CXX_COMPILER GENERATOR
# Exits non-zero, naming the step, on any failure.
set -euo pipefail

if [ $# -ne 6 ]; then
  echo "usage: $0 BUILD_DIR SOURCE_DIR CMAKE MPIEXEC CXX_COMPILER GENERATOR" >&2
  exit 2
fi
build=$1 src=$2 cmake=$3 mpiexec=$4 cxx=$5 generator=$6
work=$build/install_package
prefix=$work/prefix
outside=$work/outside-build
start=$SECONDS

fail() {
  echo "install_package: FAILED: $*" >&2
  exit 1
}
step() { echo "== [$((SECONDS - start)) s] $*"; }
# Runs a command with its output in a log; on failure shows the log and stops.
logged() {
  local log=$1
  shift
  if ! "$@" >"$log" 2>&1; then
    cat "$log" >&2
    fail "'$*' exited non-zero (log: $log)"
  fi
}

rm -rf "$work"
mkdir -p "$work"

step "cmake --install $build --prefix $prefix"
logged "$work/install.log" "$cmake" --install "$build" --prefix "$prefix"

step "checking the installed files"
for f in bin/fibreperm share/fibreperm/input/permeability.opts share/doc/fibreperm/design.md \
         include/fibreperm/couple/DragClosureStyles.h \
         lib/cmake/fibreperm/fibrepermConfig.cmake lib/cmake/fibreperm/fibrepermConfigVersion.cmake \
         lib/cmake/fibreperm/fibrepermTargets.cmake; do
  [ -f "$prefix/$f" ] || fail "$prefix/$f was not installed"
done
[ -x "$prefix/bin/fibreperm" ] || fail "$prefix/bin/fibreperm is not executable"
[ -d "$prefix/share/doc/fibreperm" ] || fail "$prefix/share/doc/fibreperm is not a directory"
for m in sys mesh fvm dem couple io; do
  [ -f "$prefix/lib/libfibreperm_$m.a" ] || fail "$prefix/lib/libfibreperm_$m.a was not installed"
done
for f in "$src"/input/*.opts; do
  [ -f "$prefix/share/fibreperm/input/$(basename "$f")" ] || fail "input/$(basename "$f") was not installed"
done
# Every public header of the six libraries, at its source-tree path under include/fibreperm.
want=$(cd "$src/src" && find sys mesh fvm dem couple io -name '*.h' | sort)
have=$(cd "$prefix/include/fibreperm" && find . -name '*.h' ! -name DragClosureStyles.h | sed 's|^\./||' | sort)
if [ "$want" != "$have" ]; then
  diff <(echo "$want") <(echo "$have") >&2 || true
  fail "installed headers differ from src/{sys,mesh,fvm,dem,couple,io}/**/*.h (< source, > installed)"
fi
# The package must not point back into the source or build tree.
if grep -l -F -e "$src" -e "$build" "$prefix"/lib/cmake/fibreperm/*.cmake >&2; then
  fail "the installed package files above name the source tree $src or the build tree $build"
fi

step "configuring tests/install/outside with CMAKE_PREFIX_PATH=$prefix"
logged "$work/outside-configure.log" "$cmake" -S "$src/tests/install/outside" -B "$outside" -G "$generator" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
found=$(sed -n 's/^fibreperm_DIR:PATH=//p' "$outside/CMakeCache.txt")
[ "$found" = "$prefix/lib/cmake/fibreperm" ] || fail "find_package(fibreperm) used '$found', not $prefix/lib/cmake/fibreperm"

step "building the outside project"
logged "$work/outside-build.log" "$cmake" --build "$outside" -j2

step "running it: $mpiexec -n 1 $outside/fibreperm_outside"
if ! "$mpiexec" -n 1 "$outside/fibreperm_outside" >"$work/outside-run.log" 2>&1; then
  cat "$work/outside-run.log" >&2
  fail "the outside program failed its checks (log: $work/outside-run.log)"
fi
cat "$work/outside-run.log"
grep -q '^PASSED' "$work/outside-run.log" || fail "the outside program did not report PASSED"

step "running the installed executable: $mpiexec -n 1 $prefix/bin/fibreperm -help"
logged "$work/fibreperm-help.log" "$mpiexec" -n 1 "$prefix/bin/fibreperm" -help
grep -q 'permeability' "$work/fibreperm-help.log" || fail "$prefix/bin/fibreperm -help does not list the permeability scene"

step "install_package: PASSED"
