#!/usr/bin/env bash
# Rewrites the scene-key table of docs/scenes.md from the schema (`ovallab keys`), between its
# markers. The test Schema.SceneDocTableIsTheSchema fails until the page holds the current table.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/app/ovallab}
table=$("$bin" keys)
awk -v table="$table" '
  /<!-- scene-table:begin/ { print; print table; skip = 1; next }
  /<!-- scene-table:end/ { skip = 0 }
  !skip { print }' docs/scenes.md > docs/scenes.md.tmp
mv docs/scenes.md.tmp docs/scenes.md
