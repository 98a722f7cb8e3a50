#!/usr/bin/env bash
# The GUI at 1e5 grains against headless, in turns: the quick scene's state 1000 steps into the
# shear, tiled 14 x 14 (100 352 grains), stepped STEPS steps on 2 threads (1) headless by
# `ovallab bench --tile 14`, (2) in the window at its default redraw rate, (3) in the window
# with --window-share SHARE (0.08: twice the default), (4) in the window redrawing once in 10 s;
# ROUNDS rounds, each figure's median. Software GL under Xvfb (apt-get install -y xvfb).
#   bash bench/gui_1e5.sh [ROUNDS [STEPS [SHARE]]]
set -euo pipefail
cd "$(dirname "$0")/.."
source bench/lib.sh
rounds=${1:-3} steps=${2:-8000} share=${3:-0.08}
work=${TMPDIR:-/tmp}/ovallab_gui_1e5
mkdir -p "$work"
[ -f "$work/q/checkpoint.bin" ] || build/app/ovallab run assets/scenes/quick.toml --out "$work/q" --stop-after 71250 \
  --quiet --no-frames --no-figures
window() {  # extra options -> particle-steps/s
  xvfb-run -a -s "-screen 0 1600x900x24" build/app/ovallab-gui assets/scenes/quick.toml --open "$work/q" --tile 14 \
    --after-steps "$steps" --quit "$@" 2>&1 | sed -n 's/.*engine \([^ ]*\) particle-steps\/s.*/\1/p'
}
headless() {
  build/app/ovallab bench assets/scenes/quick.toml --tile 14 --threads 2 --steps "$steps" --repeats 1 \
    --cache "$work/bench_cache" | awk -F'|' '/^\| 14x14 / {gsub(/ /, "", $9); print $9}'
}
declare -A r
for ((k = 0; k < rounds; ++k)); do
  r[headless]+="$(headless) "
  r[default]+="$(window) "
  r[share]+="$(window --window-share "$share") "
  r[idle]+="$(window --refresh 0.1) "
done
echo "100 352 grains, $steps steps on 2 threads, median of $rounds rounds, $(nproc) hardware threads"
for key in headless default share idle; do
  m=$(echo "${r[$key]}" | median)
  printf '%-40s %10s   (%s)\n' "$key$([ "$key" = share ] && echo " ($share)")" "$m" "${r[$key]}"
done
