#!/usr/bin/env bash
# The window recording itself against the window not recording, in turns: the quick scene's
# state 1000 steps into the shear tiled TILE (4: 8 192 grains), STEPS steps on 2 threads, the
# engine's mean particle-steps/s (1) in the window at its default redraw rate, (2) the same
# window recording a frame every EVERY steps to a movie (--record, ffmpeg's libx264 on one
# thread); ROUNDS rounds, each figure's median. Software GL under Xvfb.
#   bash bench/gui_record.sh [ROUNDS [STEPS [EVERY [TILE]]]]
set -euo pipefail
cd "$(dirname "$0")/.."
source bench/lib.sh
rounds=${1:-3} steps=${2:-20000} every=${3:-500} tile=${4:-4}
work=${TMPDIR:-/tmp}/ovallab_gui_record
mkdir -p "$work"
[ -f "$work/q/checkpoint.bin" ] || build/app/ovallab run assets/scenes/quick.toml --out "$work/q" --stop-after 71250 \
  --quiet --no-frames --no-figures
window() {  # extra options -> "particle-steps/s frames"
  xvfb-run -a -s "-screen 0 1600x900x24" build/app/ovallab-gui assets/scenes/quick.toml --open "$work/q" --tile "$tile" \
    --after-steps "$steps" --quit "$@" 2>&1 | sed -n 's/.*engine \([^ ]*\) particle-steps\/s.*/\1/p'
}
declare -A r
for ((k = 0; k < rounds; ++k)); do
  r[window]+="$(window) "
  movie="$work/movie_$k.mp4"
  rm -f "$movie"
  r[recording]+="$(window --record "$movie" --record-every "$every") "
  frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$movie")
  r[frames]+="$frames "
done
echo "quick tiled $tile, $steps steps on 2 threads, median of $rounds rounds, $(nproc) hardware threads"
for key in window recording; do
  printf '%-34s %10s   (%s)\n' "$key" "$(echo "${r[$key]}" | median)" "${r[$key]}"
done
echo "frames in each movie: ${r[frames]}(a frame every $every steps, and the first)"
