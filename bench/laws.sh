#!/usr/bin/env bash
# Every contact law x damping mode x sample on the same passes, side by side: `ovallab bench` on
# the quick scene's sheared state tiled 4 x 4 (8 192 grains), one combination after another in
# each round, ROUNDS rounds, so the machine's drift hits all alike. Prints a markdown table of
# each one's median particle-steps per second on 1 and 2 threads and its ratio to the linear
# law with local damping on the same sample (docs/speed.md).
#   bash bench/laws.sh [ROUNDS [STEPS]]      (after cmake --build build --target ovallab)
set -euo pipefail
cd "$(dirname "$0")/.."
source bench/lib.sh
rounds=${1:-3} steps=${2:-2000}
bin=build/app/ovallab
[ -x "$bin" ] || { echo "$bin is missing: cmake --build build --target ovallab" >&2; exit 2; }
cache=${TMPDIR:-/tmp}/ovallab_laws_bench/$(md5sum "$bin" | cut -c1-12)
mkdir -p "$cache"

# name | --set arguments (the sample's shape, the law, the damping, the budget)
combos=(
  "ovals 1.43, linear, local|"
  "ovals 1.43, linear, local, no budget|--set output.energy_budget=false"
  "ovals 1.43, linear, global|--set material.damping=\"global\""
  "ovals 1.43, linear, dashpot|--set material.damping=\"dashpot\""
  "ovals 1.43, rolling, local|--set material.contact_law=\"rolling\" --set material.rolling_friction=0.1"
  "ovals 1.43, rolling, dashpot|--set material.contact_law=\"rolling\" --set material.rolling_friction=0.1 --set material.damping=\"dashpot\""
  "ovals 1.43, hertz_mindlin, local|--set material.contact_law=\"hertz_mindlin\""
  "ovals 1.43, hertz_mindlin, dashpot|--set material.contact_law=\"hertz_mindlin\" --set material.damping=\"dashpot\""
  "disks, linear, local|--set sample.aspect_ratio=1.0"
  "disks, rolling, local|--set sample.aspect_ratio=1.0 --set material.contact_law=\"rolling\" --set material.rolling_friction=0.1"
  "mixed 1.43 + disks, linear, local|--set sample.aspect_ratios=[1.43,1.0]"
  "mixed 1.43 + disks, hertz_mindlin, dashpot|--set sample.aspect_ratios=[1.43,1.0] --set material.contact_law=\"hertz_mindlin\" --set material.damping=\"dashpot\""
)

declare -A rates
for ((round = 1; round <= rounds; ++round)); do
  for i in "${!combos[@]}"; do
    IFS='|' read -r name sets <<<"${combos[$i]}"
    # shellcheck disable=SC2086  # the --set arguments are this file's own words
    out=$("$bin" bench assets/scenes/quick.toml --tile 4 --steps "$steps" --repeats 3 --threads 1 --threads 2 \
      --cache "$cache/$i" $sets)
    while read -r threads rate; do
      rates[$i,$threads]+="$rate "
    done < <(awk -F'|' '$2 ~ /4x4/ {gsub(/ /, "", $8); gsub(/ /, "", $9); print $8, $9}' <<<"$out")
    echo "round $round: $name" >&2
  done
done

echo "| 8 192 grains sheared (quick scene, 4 x 4), $(nproc) cores | 1 thread | 2 threads |"
echo "|---|---|---|"
for i in "${!combos[@]}"; do
  IFS='|' read -r name _ <<<"${combos[$i]}"
  case $name in disks*) base=8 ;; mixed*) base=10 ;; *) base=0 ;; esac
  row="| $name |"
  for t in 1 2; do
    m=$(median <<<"${rates[$i,$t]}")
    b=$(median <<<"${rates[$base,$t]}")
    row+=" $(awk -v m="$m" -v b="$b" 'BEGIN {printf "%.3g (%.2fx)", m, m / b}') |"
  done
  echo "$row"
done
