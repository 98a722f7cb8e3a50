#!/usr/bin/env bash
# A sweep of 2 aspect ratios x 2 seeds of the tiny scene, run by Snakemake here: summary.csv
# and the figures; then one point interrupted (a checkpoint, no status) and the sweep rerun:
# the finished points are skipped, the interrupted one resumes.
set -euo pipefail
bin=$1 src=$2
command -v snakemake > /dev/null || { echo "SKIP: snakemake is not installed (apt-get install snakemake)"; exit 77; }
export USER=${USER:-$(id -un)}  # snakemake wants it
d=$(mktemp -d /tmp/ovallab_sweep.XXXXXX)
trap 'rm -rf "$d"' EXIT
cat > "$d/sweep.toml" <<TOML
scene = "$src/tests/protocol/data/tiny.toml"
[grid]
"sample.aspect_ratio" = [1.25, 1.43]
seed = [1, 2]
[run]
threads = 1
jobs = 2
TOML
"$bin" sweep "$d/sweep.toml" --out "$d/s" --run local
fail() { echo "FAIL: $*"; exit 1; }
[ "$(wc -l < "$d/s/summary.csv")" -eq 5 ] || fail "summary.csv has $(wc -l < "$d/s/summary.csv") lines, want a header and 4 points"
ok=$(awk -F, 'NR > 1 && $4 == 1' "$d/s/summary.csv" | wc -l)
[ "$ok" -eq 4 ] || fail "$ok of 4 points ran"
head -1 "$d/s/summary.csv" | grep -q "e_before_shear,Z_before_shear" || fail "summary columns"
head -1 "$d/s/summary.csv" | grep -q "r1_Z_loss,r1_Z_mech_loss" || fail "no Z loss per half cycle in the summary"
awk -F, 'NR == 1 {n = NF} NF != n {exit 1}' "$d/s/summary.csv" || fail "summary rows and header differ in length"
awk -F, 'NR > 1 && $5 == ""' "$d/s/summary.csv" | grep -q . && fail "a point without e before shear"
if "$bin" --version | grep -q "renderer OSMesa"; then  # a build without the renderer draws no figures
  for f in sample_aspect_ratio seed; do [ -s "$d/s/figures/$f.png" ] || fail "no figure for $f"; done
fi
# the tables of tools/paper_data.py from the sweep (what docs/data/ holds for the paper's sweeps;
# Debian's pandas): a row per run, per run and state, bands and rotations
if /usr/bin/python3 -c "import pandas" 2>/dev/null; then
  /usr/bin/python3 "$src/tools/paper_data.py" --data "$d/data" --sweep tiny "$d/s" > /dev/null
  [ "$(wc -l < "$d/data/tiny_runs.csv")" -eq 5 ] || fail "tiny_runs.csv has no row for each of the 4 runs"
  head -1 "$d/data/tiny_reversals.csv" | grep -q "qp_sff2" || fail "the reversals have no second-order relation"
  head -1 "$d/data/tiny_reversals.csv" | grep -q "rot_mean_abs_deg" || fail "the reversals have no rotation"
  awk -F, 'NR > 1' "$d/data/tiny_bands.csv" | grep -q . || fail "no bands"
fi
# interrupt one point: its run stopped at a checkpoint, its status gone
before=$(stat -c %Y "$d/s/runs/p000/status.json")
rm -rf "$d/s/runs/p003"
"$bin" run "$d/s/scenes/p003.toml" --out "$d/s/runs/p003" --stop-after 4000 --quiet --no-figures
rm -f "$d/s/summary.csv"
sleep 1
"$bin" sweep "$d/sweep.toml" --out "$d/s" --run local
[ "$(stat -c %Y "$d/s/runs/p000/status.json")" = "$before" ] || fail "a finished point ran again"
grep -q '"resumed": true' "$d/s/runs/p003/status.json" || fail "the interrupted point did not resume"
[ "$(awk -F, 'NR > 1 && $4 == 1' "$d/s/summary.csv" | wc -l)" -eq 4 ] || fail "after the resume, not all points ran"
# a failing point is a result: listed with its message
cat > "$d/bad.toml" <<TOML
scene = "$src/tests/protocol/data/tiny.toml"
[grid]
"material.kn_N_m" = [1e8, 1e2]
TOML
"$bin" sweep "$d/bad.toml" --out "$d/b" --run local
grep -q "raise kn_N_m" "$d/b/failures.csv" || fail "the failure is not listed with its message"
awk -F, 'NR == 1 {n = NF} NF != n {exit 1}' "$d/b/summary.csv" || fail "a failed point's summary row has the wrong length"
echo "PASS: sweep of 4 points, resumed, and a failure listed"
