#!/usr/bin/env bash
# Two builds of ovallab in turns on the tiled sheared state at 8 192 and 991 232 grains (1 and
# 2 threads): before and after a change in one job, so the machine's drift hits both alike.
# Prints one line per round, build and row: round, build, grains, threads, particle-steps/s.
#   git worktree add --detach /tmp/ovallab_old REV
#   cmake -S /tmp/ovallab_old -B /tmp/ovallab_old/build -DCMAKE_BUILD_TYPE=Release -DOVALLAB_TESTS=OFF
#   cmake --build /tmp/ovallab_old/build -j2 --target ovallab
#   bash bench/scale_ab.sh /tmp/ovallab_old/build/app/ovallab build/app/ovallab [ROUNDS [TILE...]]
set -euo pipefail
cd "$(dirname "$0")/.."
old=${1:?give the old ovallab} new=${2:?give the new ovallab} rounds=${3:-3}
shift 3 2>/dev/null || shift $#
tiles=("${@:-2 22}")
for b in "$old" "$new"; do [ -x "$b" ] || { echo "$b is not an ovallab binary" >&2; exit 2; }; done
# each binary prepares its tile in its own cache (checkpoint formats may differ between versions)
cache() { echo "${TMPDIR:-/tmp}/ovallab_scale_ab/$(md5sum "$1" | cut -c1-12)"; }
args=(assets/scenes/quick.toml --set sample.columns=32 --set sample.rows=64 --steps 300 --repeats 3
      --threads 1 --threads 2)
for t in ${tiles[*]}; do args+=(--tile "$t"); done
for r in $(seq "$rounds"); do
  for name in old new; do
    bin=$old; [ "$name" = new ] && bin=$new
    "$bin" bench "${args[@]}" --cache "$(cache "$bin")" 2>&1 |
      awk -F'|' -v r="$r" -v b="$name" '/^\| [0-9]/ {gsub(/ /, "", $3); gsub(/ /, "", $8); gsub(/ /, "", $9); print r, b, $3, $8, $9}'
  done
done
