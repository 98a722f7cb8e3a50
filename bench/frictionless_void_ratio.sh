#!/usr/bin/env bash
# The frictionless void ratio each aspect ratio reaches at 100 kPa (the preparation without a
# target), with the factors apart: the shape (AR 1, 1.25, 1.43, 1.67), the seed (3), the size
# distribution (the paper scenes' a in 0.75..3 mm, or a narrow 1.5..2.5 mm) and the
# compression rate (the scenes' servo caps 2e-5 and 1e-4 in the gas, or 5x slower: 4e-6 and
# 2e-5). 2048 grains (32 x 64) per run, so that the 23 runs take about 15 minutes on 2 cores;
# then the paper's 8192 grains once per oval shape (wide8192).
#   bash bench/frictionless_void_ratio.sh OUT [BIN]     ->  OUT/void_ratio.csv
set -euo pipefail
out=${1:?give an output directory}
bin=${2:-build/app/ovallab}
cd "$(dirname "$0")/.."
mkdir -p "$out"
csv=$out/void_ratio.csv
[ -f "$csv" ] || echo "aspect_ratio,seed,sizes,rate,e,Z,Z_mech,steps,wall_s" > "$csv"
one() {  # ar seed sizes rate
  local ar=$1 seed=$2 sizes=$3 rate=$4 dir="$out/ar${1}_s${2}_${3}_${4}"
  grep -q "^$ar,$seed,$sizes,$rate," "$csv" && return 0  # done before: a rerun skips it
  local set=(--set "sample.aspect_ratio=$ar" --set "seed=$seed" --set sample.columns=32 --set sample.rows=64
             --set stage.1.target_void_ratio=0 --set threads=2)
  [ "$sizes" = narrow ] && set+=(--set sample.a_min_m=1.5e-3 --set sample.a_max_m=2.5e-3)
  [ "$sizes" = wide8192 ] && set+=(--set sample.columns=64 --set sample.rows=128)  # the paper's 8192 grains
  [ "$rate" = slow ] && set+=(--set stage.1.max_strain_increment=4e-6 --set stage.1.gas_strain_increment=2e-5)
  rm -rf "$dir"
  local t0=$SECONDS
  "$bin" run assets/scenes/paper_ar143.toml --out "$dir" --stages 1 --quiet --no-figures --no-frames "${set[@]}"
  tail -1 "$dir/series.csv" | awk -F, -v ar="$ar" -v s="$seed" -v d="$sizes" -v r="$rate" -v w=$((SECONDS - t0)) \
    '{printf "%s,%s,%s,%s,%s,%s,%s,%s,%s\n", ar, s, d, r, $16, $17, $18, $1, w}' >> "$csv"
  rm -rf "$dir/snapshots" "$dir/checkpoint.bin"
}
for seed in 1 2 3; do for ar in 1.0 1.25 1.43 1.67; do one $ar $seed wide paper; done; done
for seed in 1 2; do for ar in 1.0 1.25 1.43 1.67; do one $ar $seed narrow paper; done; done
for seed in 1; do for ar in 1.25 1.43 1.67; do one $ar $seed wide slow; done; done
for seed in 1; do for ar in 1.25 1.43 1.67; do one $ar $seed wide8192 paper; done; done
cat "$csv"
