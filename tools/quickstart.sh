#!/usr/bin/env bash
# Fresh Debian 12 to a finished headless run: installs what is missing, builds (Release),
# runs the quick cyclic-shear scene and writes its series, snapshots, figures and frames.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
build/app/ovallab run assets/scenes/quick.toml --out out/quick "$@"
