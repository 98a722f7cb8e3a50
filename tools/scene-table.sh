#!/usr/bin/env bash
# Rewrites the scene-key table of docs/scenes.md from the schema (`ovallab keys`) and the sweep-file
# table of docs/sweeps.md (`ovallab keys --sweep`), between their markers. The tests
# Schema.SceneDocTableIsTheSchema and SweepFile.DocTableIsTheSchema fail until the pages hold them.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/app/ovallab}
fill() {  # fill PAGE MARKER TABLE
  awk -v table="$3" -v begin="<!-- $2:begin" -v end="<!-- $2:end" '
    index($0, begin) == 1 { print; print table; skip = 1; next }
    index($0, end) == 1 { skip = 0 }
    !skip { print }' "$1" > "$1.tmp"
  mv "$1.tmp" "$1"
}
fill docs/scenes.md scene-table "$("$bin" keys)"
fill docs/sweeps.md sweep-table "$("$bin" keys --sweep)"
