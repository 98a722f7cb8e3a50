#!/usr/bin/env bash
# The shape-law trade, small: the quick scene's ovals (AR 1.43, seeds 1-3: the seed scatter)
# against disks with the rolling law at mu_r 0 .. 0.3, each compared with ovals seed 1
# (docs/protocols.md). Usage: bash bench/shape_law_small.sh OUT_DIR [OVALLAB]
set -euo pipefail
out=${1:?give an output directory}
bin=${2:-build/app/ovallab}
scene=assets/scenes/quick.toml
mkdir -p "$out"
run() {
  local name=$1
  shift
  rm -rf "${out:?}/$name"
  "$bin" run "$scene" --out "$out/$name" --quiet --no-frames --no-figures --set threads=1 "$@"
}
run ovals_s1
run ovals_s2 --set seed=2
run ovals_s3 --set seed=3
for mu in 0 0.05 0.1 0.2 0.3; do
  run "disks_mu$mu" --set sample.aspect_ratio=1.0 --set 'material.contact_law="rolling"' --set "material.rolling_friction=$mu"
done
for r in ovals_s2 ovals_s3 disks_mu0 disks_mu0.05 disks_mu0.1 disks_mu0.2 disks_mu0.3; do
  "$bin" compare "$out/ovals_s1" "$out/$r"
done
"$bin" figure "$out"/ovals_s1 "$out"/ovals_s2 "$out"/ovals_s3 "$out"/disks_mu0 "$out"/disks_mu0.1 "$out"/disks_mu0.3 \
  --label "ovals AR 1.43 seed 1" --label "ovals seed 2" --label "ovals seed 3" --label "disks mu_r 0" \
  --label "disks mu_r 0.1" --label "disks mu_r 0.3" --kind all --out "$out/shape_law.png"
