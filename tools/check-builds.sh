#!/usr/bin/env bash
# Builds every documented build option in a build directory of its own and runs its tests, so
# that each option is shown to build all it enables. Slow (a full build each): for a release
# or after changing the CMake files, not for CI.
#   bash tools/check-builds.sh [OPTION-SET ...]    e.g. asan tsan werror norender nogui
set -euo pipefail
cd "$(dirname "$0")/.."
declare -A flags=(
  [werror]="-DOVALLAB_WERROR=ON"
  [asan]="-DOVALLAB_ASAN=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo"
  [tsan]="-DOVALLAB_TSAN=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo"
  [norender]="-DOVALLAB_RENDER=OFF"
  [nogui]="-DOVALLAB_GUI=OFF"
)
sets=("$@")
[ ${#sets[@]} -gt 0 ] || sets=(werror asan tsan norender nogui)
status=0
for s in "${sets[@]}"; do
  dir="build-check-$s"
  start=$SECONDS
  echo "== $s: cmake ${flags[$s]}"
  if cmake -S . -B "$dir" ${flags[$s]} >/dev/null && cmake --build "$dir" -j"$(nproc)" >"$dir.log" 2>&1 &&
     (cd "$dir" && TSAN_OPTIONS="halt_on_error=1" setarch "$(uname -m)" -R ctest -j"$(nproc)" --output-on-failure >>"../$dir.log" 2>&1); then
    echo "   $s: built and passed in $((SECONDS - start)) s ($(grep -o 'out of [0-9]*' "$dir.log" | tail -1 | cut -d' ' -f3) tests)"
  else
    echo "   $s: FAILED after $((SECONDS - start)) s; see $dir.log"
    status=1
  fi
done
exit $status
