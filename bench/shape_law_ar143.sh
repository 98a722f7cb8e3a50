#!/usr/bin/env bash
# The shape-law trade of docs/protocols.md at the paper's size: `ovallab trade` with the paper's
# AR 1.43 sample (8192 ovals, its first shear cycle, as bench/trade_ar143.sh) as the reference,
# its noise floor and two more seeds (the ovals' seed scatter), against disks with the rolling
# law at mu_r = 0, 0.05, 0.1, 0.2, 0.3, 0.5, 0.8 (MUS) on the same protocol: the same compression to 100 kPa with
# the same target void ratio, which frictionless disks cannot reach, so they take the closest
# packing (the frictionless one), then the same shear. About 40 minutes on 2 cores.
#   bash bench/shape_law_ar143.sh [OUT]    (default /tmp/shape_law_ar143; OUT must be new)
set -euo pipefail
cd "$(dirname "$0")/.."
source bench/lib.sh
out=${1:-/tmp/shape_law_ar143}
bin=${OVALLAB:-build/app/ovallab}
scene=$(mktemp --suffix=.toml)
trap 'rm -f "$scene"' EXIT
ar143_one_cycle "$scene" "AR 1.43 ovals against disks with rolling resistance, one cycle"
disks='sample.aspect_ratio=1.0;material.contact_law="rolling";stage.1.unreachable="closest"'
args=()
for mu in ${MUS:-0 0.05 0.1 0.2 0.3 0.5 0.8}; do
  args+=(--variant "disks mu_r $mu: $disks;material.rolling_friction=$mu")
done
"$bin" trade "$scene" --out "$out" --seeds 2 "${args[@]}"
