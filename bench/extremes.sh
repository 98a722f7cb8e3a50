#!/usr/bin/env bash
# The extremes matrix: the quick scene (512 ovals, one shear cycle to +-0.2 %) pushed to each
# extreme of issue 10 with `ovallab run --set`. For each: the exit status, the run's end, the
# largest energy-balance residual of its rows, the largest |q/p|, whether any NaN or inf reached
# series.csv, and the message when the run stopped. Writes the table of docs/trade.md (markdown).
#   bash bench/extremes.sh [OUT] > extremes.md      (about 3 minutes on 2 cores)
set -uo pipefail
cd "$(dirname "$0")/.."
out=${1:-/tmp/ovallab_extremes}
bin=${OVALLAB:-build/app/ovallab}
rm -rf "$out"; mkdir -p "$out"
base=(--set stage.2.cycles=1 --set stage.2.amplitude=0.002)
cases=(
  "as written|"
  "AR 5|sample.aspect_ratio=5"
  "AR 3, pointed ends (r/b 0.05)|sample.aspect_ratio=3 sample.end_radius_ratio=0.05"
  "AR 1.67, pointed ends (r/b 0.05)|sample.aspect_ratio=1.67 sample.end_radius_ratio=0.05"
  "size ratio 10|sample.a_min_m=0.25e-3"
  "very soft (kn = kt = 1e5 N/m)|material.kn_N_m=1e5 material.kt_N_m=1e5"
  "soft (kn = kt = 1e6 N/m)|material.kn_N_m=1e6 material.kt_N_m=1e6"
  "very stiff, dt as written (kn = kt = 1e11)|material.kn_N_m=1e11 material.kt_N_m=1e11"
  "very stiff, dt_fraction 0.2 (kn = kt = 1e11)|material.kn_N_m=1e11 material.kt_N_m=1e11 time.dt_fraction=0.2"
  "dt above critical (dt_fraction 1.5)|time.dt_fraction=1.5"
  "dt above critical, forced|time.dt_fraction=1.5 time.force_unstable=true"
  "inertial number 0.01 (strain 1.5e-5 per step)|stage.2.strain_increment=1.5e-5"
  "inertial number 0.1 (strain 1.5e-4 per step)|stage.2.strain_increment=1.5e-4"
  "friction 0 in shear|stage.2.friction=0"
  "friction 10 in shear|stage.2.friction=10"
  "no damping in shear|stage.2.damping_coefficient=0"
  "no damping at all|material.damping=\"none\""
  "a cell four grains wide|sample.columns=4"
  "a cell three grains wide (refused: it shrinks below two diameters)|sample.columns=3"
)
col() { awk -F, -v want="$2" 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next } { print $c[want] }' "$1"; }
echo "| case | exit | steps | largest abs(energy residual) | max abs(q/p) in shear | max I in shear | NaN in series | message |"
echo "|---|---|---|---|---|---|---|---|"
k=0
for c in "${cases[@]}"; do
  name=${c%%|*} sets=${c#*|}
  args=("${base[@]}")
  for s in $sets; do args+=(--set "$s"); done
  dir=$out/$k; k=$((k + 1))
  timeout 300 "$bin" run assets/scenes/quick.toml --out "$dir" --quiet --no-frames --no-figures "${args[@]}" > "$dir.log" 2>&1
  rc=$?
  s=$dir/series.csv steps=- res=- qp=- inertial=- nan=-
  if [ -s "$s" ]; then
    steps=$(col "$s" step | tail -1)
    res=$(col "$s" energy_residual | awk '{ x = $1 < 0 ? -$1 : $1; if (x > m) m = x } END { printf "%.2g", m }')
    shear() { awk -F, -v want="$1" 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
      $c["stage"] == 1 { x = $c[want] < 0 ? -$c[want] : $c[want]; if (x > m) m = x; n++ } END { if (n) printf "%.3g", m; else printf "-" }' "$s"; }
    qp=$(shear q_over_p)
    inertial=$(shear inertial_number)
    grep -qiE "nan|inf" <(tail -n +2 "$s") && nan=yes || nan=no
  fi
  msg=$( [ $rc -eq 0 ] && echo "" || grep -m1 'error:' "$dir.log" | sed 's/^ovallab run: error: //' | tr '|' '/' | cut -c1-330)
  [ $rc -eq 124 ] && msg="still running after 300 s (stopped by the bench)"
  echo "| $name | $rc | $steps | $res | $qp | $inertial | $nan | $msg |"
done
