#!/usr/bin/env bash
# The trade table of docs/trade.md: the paper's AR 1.43 sample, its first shear cycle (two reversals;
# the three cycles cost three times as much and the first is where the variants differ most),
# against the time step, the strain increment, the shear damping and the contact stiffness,
# with the noise floor and 3 seeds. About 20 minutes on 2 cores.
#   bash bench/trade_ar143.sh [OUT]    (default /tmp/trade_ar143; OUT must be new: a trade never
#   writes over another)
set -euo pipefail
cd "$(dirname "$0")/.."
source bench/lib.sh
out=${1:-/tmp/trade_ar143}
bin=${OVALLAB:-build/app/ovallab}
scene=$(mktemp --suffix=.toml)
trap 'rm -f "$scene"' EXIT
ar143_one_cycle "$scene" "AR 1.43, one cycle"
"$bin" trade "$scene" --out "$out" --seeds 2 \
  --vary time.dt_fraction=0.15,0.5,0.8 \
  --vary stage.2.strain_increment=5e-7,1e-6,2e-6 \
  --vary stage.2.damping_coefficient=0,0.2,0.5 \
  --vary material.kn_N_m=2.5e7,5e7,2e8
