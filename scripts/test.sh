#!/usr/bin/env bash
# Installs what is missing, builds everything, and runs the whole suite under
# ctest (one process per test, so SystemC elaborates once per process).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
cd build
# Each test carries its label's timeout (cmake/VrwKit.cmake); pick a level with -L unit|bench|paper-table|cli|slow.
ctest --output-on-failure -j"$(nproc)" "$@"
# The whole suite (no arguments) then runs the unit and CLI tests of the golden casters and the
# kit again under AddressSanitizer + UBSan (scripts/sanitize.sh: its own build, build-asan), and
# ends with a reproducible smoke run of each parser's fuzz target
# (clang's libFuzzer, ASan + UBSan; 10,000 inputs from a fixed seed; tests/fuzz/README.md has the
# long runs).
if [ $# -eq 0 ]; then
  cd ..
  scripts/sanitize.sh
  scripts/fuzz.sh -n 10000 -r 1
fi
