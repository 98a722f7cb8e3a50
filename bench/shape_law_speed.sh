#!/usr/bin/env bash
# Particle-steps per second of the paper's AR 1.43 ovals (linear law) against disks with the
# rolling law (mu_r 0.1), each on its own sheared 8192-grain state (`ovallab bench`, the state
# cached after the first preparation), the two taking turns ROUNDS times; prints each one's
# median per thread count and the ratio. About 10 minutes on 2 cores, half of it the two
# preparations.   bash bench/shape_law_speed.sh [ROUNDS]
set -euo pipefail
cd "$(dirname "$0")/.."
source bench/lib.sh
rounds=${1:-3}
bin=${OVALLAB:-build/app/ovallab}
work=${TMPDIR:-/tmp}/ovallab_shape_law_speed
mkdir -p "$work"
scene=assets/scenes/paper_ar143.toml
disks=(--set sample.aspect_ratio=1.0 --set 'material.contact_law="rolling"' --set material.rolling_friction=0.1
       --set 'stage.1.unreachable="closest"')
bench() {  # name args... -> "rate1 rate2"
  local name=$1
  shift
  "$bin" bench "$scene" --cache "$work/$name" --steps 2000 --repeats 3 --threads 1 --threads 2 "$@" |
    awk -F'|' '/^\| 1x1 / {gsub(/ /, "", $8); gsub(/ /, "", $9); printf "%s ", $9}'
}
declare -A r
for ((k = 0; k < rounds; ++k)); do
  read -r a b <<<"$(bench ovals)"; r[o1]+="$a "; r[o2]+="$b "
  read -r a b <<<"$(bench disks "${disks[@]}")"; r[d1]+="$a "; r[d2]+="$b "
done
declare -A m
for key in o1 o2 d1 d2; do m[$key]=$(echo "${r[$key]}" | median); done
echo "8192 grains sheared, median of $rounds rounds (each the median of 3 runs of 2000 steps), $(nproc) hardware threads"
printf '%-40s %12s %12s\n' "" "1 thread" "2 threads"
printf '%-40s %12s %12s\n' "ovals AR 1.43, linear law" "${m[o1]}" "${m[o2]}"
printf '%-40s %12s %12s\n' "disks, rolling law mu_r 0.1" "${m[d1]}" "${m[d2]}"
printf '%-40s %12s %12s\n' "disks / ovals" "$(awk -v a="${m[d1]}" -v b="${m[o1]}" 'BEGIN {printf "%.2f", a / b}')" \
  "$(awk -v a="${m[d2]}" -v b="${m[o2]}" 'BEGIN {printf "%.2f", a / b}')"
