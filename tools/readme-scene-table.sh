#!/usr/bin/env bash
# Rewrites the README's scene table from the schema (`ovallab keys`), between its markers.
# The test Schema.ReadmeTableIsTheSchema fails until the README holds the current table.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/app/ovallab}
table=$("$bin" keys)
awk -v table="$table" '
  /<!-- scene-table:begin/ { print; print table; skip = 1; next }
  /<!-- scene-table:end/ { skip = 0 }
  !skip { print }' README.md > README.md.tmp
mv README.md.tmp README.md
