#!/usr/bin/env bash
# The paper's three samples end to end, one after the other: each is prepared (ovallab run
# --stages 1), then sheared (--resume), timed apart. Prints per sample the preparation's steps,
# trials and time, the shear's steps and time, e and Z before shear, q/p and Z at each reversal,
# and the preparation's time as a fraction of the shear's.
#   bash bench/paper.sh [OUT_DIR [BIN]]       (default out/paper, build/app/ovallab)
#   SCENES="quick paper_disks" bash bench/paper.sh ...   other scenes of assets/scenes
#   PRESET=balanced bash bench/paper.sh ...               with a preset (docs/trade.md)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/paper}
bin=${2:-build/app/ovallab}
mkdir -p "$out"
# the value of column $2 in the rows of series.csv $1 picked by the awk condition $3
column() { awk -F, -v want="$2" 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next } '"$3"' { print $c[want] }' "$1"; }
printf '%-12s %8s %8s %6s %8s %9s %8s %6s %8s %7s %-40s %-36s %9s %17s\n' sample prep_st stepped trials prep_s shear_st shear_s e Z Z_mech \
  "q/p at reversals" "Z at reversals" prep/shear "info: prep/shear s"
# the steps a preparation stepped, trials included, from its run's last line
total=0
for name in ${SCENES:-paper_ar125 paper_ar143 paper_ar167}; do
  dir=$out/$name
  rm -rf "$dir"
  t0=$(date +%s.%N)
  "$bin" run assets/scenes/$name.toml --out "$dir" --stages 1 --no-frames --no-figures ${PRESET:+--preset "$PRESET"} > "$dir.prep.log" 2>&1
  t1=$(date +%s.%N)
  "$bin" run --resume "$dir" --no-frames > "$dir.shear.log" 2>&1
  t2=$(date +%s.%N)
  prep=$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')
  shear=$(awk -v a="$t1" -v b="$t2" 'BEGIN { print b - a }')
  total=$(awk -v a="$total" -v b="$t2" -v c="$t0" 'BEGIN { print a + b - c }')
  s=$dir/series.csv
  prep_steps=$(column "$s" step '$c["stage"] == 0' | tail -1)
  shear_steps=$(( $(column "$s" step 'NR > 1' | tail -1) - prep_steps ))
  trials=$(( $(grep -c "restart from step" "$dir.prep.log" || true) + 1 ))
  before=$(column "$s" void_ratio '$c["stage"] == 0' | tail -1)
  z=$(column "$s" Z '$c["stage"] == 0' | tail -1)
  zm=$(column "$s" Z_mech '$c["stage"] == 0' | tail -1)
  # the reversal rows: the last row of each half cycle
  rev() { awk -F, -v want="$1" 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
    $c["stage"] == 1 { key = $c["cycle"] $c["phase"]; if (key != last && last != "") printf "%+.3f ", prev; last = key; prev = $c[want] }
    END { printf "%+.3f", prev }' "$s"; }
  stepped=$(grep -o '[0-9]* steps stepped' "$dir.prep.log" | tail -1 | cut -d' ' -f1)
  # what ovallab info expected of the two parts
  est=$("$bin" info "$dir/scene.toml" | grep '^run time' | sed -E 's/.*preparation ~([0-9]+) s, shear ~([0-9]+) s.*/\1 \2/')
  printf '%-12s %8s %8s %6s %8.1f %9s %8.1f %6.4f %8.3f %7.3f %-40s %-36s %9.3f %17s\n' "$name" "$prep_steps" "$stepped" "$trials" "$prep" \
    "$shear_steps" "$shear" "$before" "$z" "$zm" "$(rev q_over_p)" "$(rev Z)" "$(awk -v a="$prep" -v b="$shear" 'BEGIN { print a / b }')" "$est"
done
echo "the samples end to end: $(awk -v t="$total" 'BEGIN { printf "%.0f", t }') s on $(nproc) cores"
