#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz (clang, ASan + UBSan) and runs each on its corpus.
#   scripts/fuzz.sh                 30 s per target
#   scripts/fuzz.sh -t 600          600 s per target
#   scripts/fuzz.sh -n 10000 -r 1   10,000 executions per target from seed 1: the same inputs
#                                   every time (what CI runs, scripts/test.sh: a smoke run that
#                                   cannot fail by luck; the long runs explore)
#   scripts/fuzz.sh -n 10000000     10 M executions per target (the issue's long run)
#   scripts/fuzz.sh -n 1000 vtk     one target
#   scripts/fuzz.sh -s ...          skip the build and the seeds (runs of several targets at once)
#   scripts/fuzz.sh -q ...          long runs: ASan keeps no allocation stacks (malloc_context_size=0,
#                                   a fifth of fuzz_raw_layout's CPU was that bookkeeping); a finding
#                                   is then replayed through the target for its full report
# The corpus a run grows is kept in <build>/corpus/<target>/ (the next run starts from it);
# findings land in <build>/findings/<target>/ and the script exits 1. A finding's input goes to
# tests/fuzz/regressions/<target>/ once it is fixed (see tests/fuzz/README.md).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
build=${VRW_FUZZ_BUILD:-build-fuzz}
limit=(-max_total_time=30)
skip_build=0
seed=()
asan_extra=""
while getopts "t:n:r:sq" o; do
  case $o in
    s) skip_build=1 ;;
    q) asan_extra=":malloc_context_size=0" ;;
    t) limit=(-max_total_time="$OPTARG") ;;
    n) limit=(-runs="$OPTARG") ;;
    r) seed=(-seed="$OPTARG") ;;
    *) exit 2 ;;
  esac
done
shift $((OPTIND - 1))
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(nrrd_attached nrrd_detached raw_layout off vtk tf_json)

if [ $skip_build -eq 0 ]; then
  CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DVRW_FUZZ=ON -DVRW_TESTS=OFF \
    -DVRW_BENCHMARKS=OFF >/dev/null
  cmake --build "$build" -j"$(nproc)" --target fuzz
  data=$(sed -n 's/^VRW_DATA_DIR:PATH=//p' "$build/CMakeCache.txt")
  "$build/tests/fuzz/fuzz_make_seeds" "$data" "$build/seeds"
fi

# Leaks inside teem and zlib that vrw cannot free are named one by one in the suppression file.
export ASAN_OPTIONS=halt_on_error=1:abort_on_error=0$asan_extra
export LSAN_OPTIONS="suppressions=$root/scripts/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
status=0
for t in "${targets[@]}"; do
  case $t in
    tf_json | raw_layout | off) max_len=4096 ;;
    *) max_len=8192 ;;
  esac
  corpus=$build/corpus/$t findings=$build/findings/$t
  mkdir -p "$corpus" "$findings"
  dirs=("$corpus")
  for d in "$build/seeds/$t" tests/fuzz/seeds/$t tests/fuzz/regressions/$t; do [ ! -d "$d" ] || dirs+=("$d"); done
  log=$build/fuzz_$t.log
  rc=0
  "$build/tests/fuzz/fuzz_$t" "${dirs[@]}" "${limit[@]}" "${seed[@]}" -max_len=$max_len -timeout=10 -rss_limit_mb=2048 \
    -malloc_limit_mb=512 -print_final_stats=1 -artifact_prefix="$findings/" >"$log" 2>&1 || rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  secs=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  if [ $rc -eq 72 ]; then  # libFuzzer's exit code when interrupted (^C): no finding
    echo "fuzz_$t: interrupted after ${execs:-?} executions, no finding"
  elif [ $rc -ne 0 ]; then
    status=1
    echo "fuzz_$t: FINDING (exit $rc) after ${execs:-?} executions; see $log and $findings/"
    grep -m3 -E "ERROR|runtime error|fuzz:|uncaught" "$log" || true
  else
    echo "fuzz_$t: ${execs:-?} executions (${secs:-?}/s), no finding; corpus $(ls "$corpus" | wc -l) inputs"
  fi
done
exit $status
