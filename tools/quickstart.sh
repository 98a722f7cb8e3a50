#!/usr/bin/env bash
# Fresh Debian 12 to a finished headless run: installs what is missing, builds what the lab
# runs (the `lab` target: ovallab, ovallab-gui, the Python module; Release), runs the quick
# cyclic-shear scene and writes its series, snapshots, figures and frames. The tests and
# benches are installed and built by tools/test.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DOVALLAB_TESTS=OFF >/dev/null
cmake --build build -j"$(nproc)" --target lab
build/app/ovallab run assets/scenes/quick.toml --out out/quick "$@"
