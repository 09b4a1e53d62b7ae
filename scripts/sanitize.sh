#!/usr/bin/env bash
# The AddressSanitizer + UBSan build (-fsanitize=address,undefined,float-cast-overflow,
# -fno-sanitize-recover=all, halt_on_error: the first report stops the program) and the tests CI
# runs under it (scripts/test.sh calls this):
#   - ctest -L unit: the golden casters' and the kit's tests, the passthrough model's block tests,
#     and the fuzz targets' replay of their seeds and findings (tests/fuzz/);
#   - ctest -L cli: the real binary's tests of this build (tests/foundation/test_cli.cpp: the
#     bad-input, exit-code and no-leftover-file tests; the passthrough model's CLI tests), but
#     two, excluded by name below.
# Scope, for CI's time budget: the golden casters, the kit and its passthrough model. Measured
# without ccache (CCACHE_DISABLE=1, clean build dir) on the shared machine: 533 s of CPU to build,
# 68 s to test, so about 5 min of wall on 2 idle cores. The four architecture models are not
# built here: their libraries alone took 591 s more CPU the same way (the step about doubled,
# leaving scripts/test.sh at its 20-min limit with no margin). Their unit tests were run under
# this build by hand: VOGUE, VIRIM, Cell and Cube-3 clean but for four CellMfc tests, whose SPU
# thread throws on purpose: ASan then reports a stack-buffer-overflow inside SystemC's own
# exception handler, a false report (Debian's SystemC runs SC_THREADs on QuickThreads stacks that
# ASan cannot follow: its "ignoring requested __asan_handle_no_return" warning, google/sanitizers
# issue 189), so model tests that throw inside a thread cannot run here.
# Leaks inside teem and zlib are suppressed one by one in scripts/lsan.supp.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${VRW_ASAN_BUILD:-build-asan}
# clang (installed for the fuzz targets) at -O1 with line tables only, for compile time: reports
# still name file and line.
flags="-O1 -gline-tables-only -DNDEBUG"
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DVRW_SANITIZE=ON -DVRW_BENCHMARKS=OFF \
  -DVRW_MODELS=passthrough -DCMAKE_C_FLAGS_RELEASE="$flags" -DCMAKE_CXX_FLAGS_RELEASE="$flags" >/dev/null
cmake --build "$build" -j"$(nproc)" --target unit-tests test_cli vrw
# Every report goes to a file of $logs as well as failing its test: a CLI test that matches its
# expected output (PASS_REGULAR_EXPRESSION ignores the exit code) would pass on a report made
# after the output, so the script fails on any report file after the runs. It also keeps ASan's
# warning about SystemC's coroutine stacks (__asan_handle_no_return, not an error) off stderr,
# where the one-line tests would count it. (The GoogleTest entries set ASAN_OPTIONS=detect_leaks=0
# themselves, cmake/VrwKit.cmake: their ASan reports fail them through the exit code.)
logs=$PWD/$build/sanitizer-logs
rm -rf "$logs" && mkdir -p "$logs"
export ASAN_OPTIONS=halt_on_error=1:log_path=$logs/asan
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:log_path=$logs/ubsan
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
# Excluded by name: Cli.BadInputsAreRefusedBeforeMemoryIsSpent runs vrw under `ulimit -v`, where
# ASan cannot reserve its shadow memory (terabytes of address space); its inputs are fuzz seeds,
# replayed above. Sweep.ReportInChromium sweeps the Cube-3 model, which this build leaves out.
excluded='^(Cli\.BadInputsAreRefusedBeforeMemoryIsSpent|Sweep\.ReportInChromium)$'
cd "$build"
status=0
ctest --output-on-failure -j"$(nproc)" -L unit "$@" || status=1
ctest --output-on-failure -j"$(nproc)" -L cli -E "$excluded" "$@" || status=1
if grep -l -E "ERROR: (Address|Leak)Sanitizer|runtime error:" "$logs"/* 2>/dev/null; then
  grep -h -A30 -E "ERROR: (Address|Leak)Sanitizer|runtime error:" "$logs"/* | head -200
  status=1
fi
exit $status
