#!/usr/bin/env bash
# Builds engine_bench at REV (say, the parent of a speed-up) in its own git worktree and prints
# its path, for OLD=... bash bench/lammps/compare.sh: before and after in one run.
#   bash bench/lammps/old_bench.sh REV [DIR]     (default DIR: /tmp/ovallab_old_REV)
set -euo pipefail
cd "$(dirname "$0")/../.."
rev=$(git rev-parse --short "${1:?give a commit, e.g. HEAD~1}")
dir=${2:-${TMPDIR:-/tmp}/ovallab_old_$rev}
[ -d "$dir" ] || git worktree add --detach "$dir" "$rev" >&2
cmake -S "$dir" -B "$dir/build" -DCMAKE_BUILD_TYPE=Release -DOVALLAB_TESTS=OFF >&2
cmake --build "$dir/build" -j2 --target engine_bench >&2
echo "$dir/build/bench/engine_bench"
