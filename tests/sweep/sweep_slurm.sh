#!/usr/bin/env bash
# The sweep of sweep_local.sh on a real one-node Slurm cluster (tools/slurm-local.sh), through
# Snakemake's Slurm executor, and as the generated job array. Skips, with the reason, when
# Slurm is not installed, not root, or the cluster cannot start here.
set -euo pipefail
bin=$1 src=$2
command -v snakemake > /dev/null || { echo "SKIP: snakemake is not installed"; exit 77; }
command -v slurmctld > /dev/null || { echo "SKIP: Slurm is not installed (apt-get install slurm-wlm munge)"; exit 77; }
[ "$(id -u)" -eq 0 ] || { echo "SKIP: a one-node Slurm needs root (slurmd switches to the job's user)"; exit 77; }
export OVALLAB_SLURM_DIR=$(mktemp -d /tmp/ovallab_slurm.XXXXXX)
if ! bash "$src/tools/slurm-local.sh" start > "$OVALLAB_SLURM_DIR/start.log" 2>&1; then
  echo "SKIP: the one-node Slurm cannot start here: $(tail -1 "$OVALLAB_SLURM_DIR/start.log")"
  exit 77
fi
export SLURM_CONF=$OVALLAB_SLURM_DIR/etc/slurm.conf USER=${USER:-$(id -un)}
d=$(mktemp -d /tmp/ovallab_sweep_slurm.XXXXXX)
trap 'bash "$src/tools/slurm-local.sh" stop > /dev/null 2>&1; rm -rf "$d"' EXIT
cat > "$d/sweep.toml" <<TOML
scene = "$src/tests/protocol/data/tiny.toml"
[grid]
"sample.aspect_ratio" = [1.25, 1.43]
seed = [1, 2]
[slurm]
partition = "debug"
TOML
fail() { echo "FAIL: $*"; exit 1; }
"$bin" sweep "$d/sweep.toml" --out "$d/s" --run slurm
[ "$(awk -F, 'NR > 1 && $4 == 1' "$d/s/summary.csv" | wc -l)" -eq 4 ] || fail "snakemake --slurm: not all points ran"
grep -c . "$OVALLAB_SLURM_DIR/log/jobcomp.txt" | awk '{ exit $1 < 5 }' || fail "fewer than 5 Slurm jobs recorded"
# and the generated job array, without Snakemake
"$bin" sweep "$d/sweep.toml" --out "$d/a" --run none
(cd "$d/a" && bash slurm_array.sh)
for i in $(seq 120); do [ -s "$d/a/summary.csv" ] && break; sleep 1; done
[ "$(awk -F, 'NR > 1 && $4 == 1' "$d/a/summary.csv" | wc -l)" -eq 4 ] || fail "the job array: not all points ran"
echo "PASS: the sweep on Slurm, through snakemake --slurm and as a job array"
cat "$d/s/summary.csv"
