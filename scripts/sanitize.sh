#!/usr/bin/env bash
# The AddressSanitizer + UBSan build (-fsanitize=address,undefined,float-cast-overflow,
# -fno-sanitize-recover=all: the first report stops the program) and the tests CI runs under it
# (scripts/test.sh calls this):
#   - ctest -L unit: the golden casters' and the kit's tests, the block tests of the models built
#     here, and the fuzz targets' replay of their seeds and findings (tests/fuzz/);
#   - the bad-input tests of the real binary: Cli.BadInputsFailWithOneLine,
#     Cli.AFailedModelRunLeavesNoWaveform, KitCli.SkeletonBadRegisterIsOneLine.
#     Cli.BadInputsAreRefusedBeforeMemoryIsSpent is left out: it runs vrw under `ulimit -v`, and
#     ASan cannot reserve its shadow memory there; its inputs are fuzz seeds, replayed above.
# Scope, for CI's time budget: the golden casters, the kit and its passthrough model; the
# architecture models (Cube-3, VOGUE, VIRIM, Cell), benches, paper tables and benchmarks are not
# built here. Leaks inside teem and zlib are suppressed one by one in scripts/lsan.supp.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${VRW_ASAN_BUILD:-build-asan}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DVRW_SANITIZE=ON -DVRW_BENCHMARKS=OFF \
  -DVRW_MODELS=passthrough >/dev/null
cmake --build "$build" -j"$(nproc)" --target unit-tests test_cli vrw
export ASAN_OPTIONS=halt_on_error=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
cd "$build"
ctest --output-on-failure -j"$(nproc)" -L unit "$@"
ctest --output-on-failure -j"$(nproc)" "$@" \
  -R '^(Cli\.(BadInputsFailWithOneLine|AFailedModelRunLeavesNoWaveform)|KitCli\.SkeletonBadRegisterIsOneLine)$'
