#!/usr/bin/env bash
# The timeline's two pictures in docs/gui.md, taken as a user takes them: the window under
# Xvfb, driven by xdotool (the widgets' places from OVALLAB_GUI_TEST=1), the S key's screenshot.
#   bash tools/gui_screenshots.sh scrub  OUT.png          quick scene to step 1500, dragged back
#   bash tools/gui_screenshots.sh replay OUT.png RUN_DIR  a finished run replayed, cursor dragged
# Needs Xvfb and xdotool (bash tools/install-deps.sh --test) and a build in build/.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=$1 out=$2 run=${3:-}
work=$(mktemp -d)
trap 'kill "$gui" "$xvfb" 2>/dev/null || true; rm -rf "$work"' EXIT
Xvfb -displayfd 3 -screen 0 1600x900x24 -nolisten tcp 3>"$work/display" 2>/dev/null &
xvfb=$!
for _ in $(seq 50); do [ -s "$work/display" ] && break; sleep 0.1; done
export DISPLAY=:$(cat "$work/display")
gui_exe=$PWD/build/app/ovallab-gui
case $mode in
  scrub) args=("$PWD/assets/scenes/quick.toml" --after-steps 1500 --history-every 250) ready="paused at step 1500" to=0.4 ;;
  replay) args=(--replay "$(realpath "$run")") ready="replaying" to=0.62 ;;
  *) echo "gui_screenshots.sh: give scrub or replay" >&2; exit 2 ;;
esac
(cd "$work" && OVALLAB_GUI_TEST=1 exec "$gui_exe" "${args[@]}" > "$work/log" 2>&1) &
gui=$!
wait_for() { for _ in $(seq 600); do grep -q "$1" "$work/log" && return 0; sleep 0.1; done; cat "$work/log" >&2; exit 1; }
rect() { grep "ovallab-gui: rect $1 " "$work/log" | tail -1 | cut -d' ' -f4-; }
wait_for "rect timeline"
wait_for "$ready"
sleep 0.5
read -r x0 y0 x1 y1 < <(rect timeline)
y=$(((y0 + y1) / 2))
xdotool mousemove $((x1 - 4)) $y; sleep 0.2; xdotool mousedown 1
for k in 1 2 3 4; do
  sleep 0.15
  xdotool mousemove "$(awk -v a="$x0" -v b="$x1" -v f="$to" -v k="$k" 'BEGIN { g = 1 - (1 - f) * k / 4; print int(a + g * (b - a)) }')" $y
done
sleep 0.2; xdotool mouseup 1
if [ "$mode" = scrub ]; then wait_for "(exact: "; else sleep 1.5; fi
# the pointer off the widgets (no tooltip in the picture), over the window for the key
read -r cx0 cy0 cx1 cy1 < <(rect cell)
xdotool mousemove $((cx1 + 5)) $((cy0 + 5)); sleep 0.6
xdotool key s
wait_for "screenshot "
shot=$(grep -o 'screenshot ovallab-gui-out/[^ ]*\.png' "$work/log" | tail -1 | cut -d' ' -f2)
xdotool key ctrl+q
wait "$gui" || true
cp "$work/$shot" "$out"
grep -E "at step|snapshot|replaying" "$work/log" | grep -v rect | tail -4
echo "$out"
