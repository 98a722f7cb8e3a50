#!/usr/bin/env bash
# Installs what the tests need, builds every target (Release) and runs the whole test suite.
# At the end it lists each skipped test with its reason, and each failed one with its output.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh --test
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DOVALLAB_TESTS=ON >/dev/null
cmake --build build -j"$(nproc)"
rc=0
ctest --test-dir build --output-on-failure -j"$(nproc)" --output-junit ctest-junit.xml "$@" || rc=$?
python3 tools/ctest-summary.py build/ctest-junit.xml || true
exit $rc
