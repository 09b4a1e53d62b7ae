#!/usr/bin/env bash
# Installs what is missing, builds everything, and runs the whole suite under
# ctest (one process per test, so SystemC elaborates once per process).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
cd build
ctest --output-on-failure -j"$(nproc)" --timeout 900
