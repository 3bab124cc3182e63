#!/usr/bin/env bash
# Fuzzing (issue 20): every libFuzzer target of fuzz/ (PLY, OBJ + MTL, the BOP JSONs, the results
# CSV, PNG/JPEG through hippo's image reader, the external prior's output folder) for SECONDS each,
# built with Debian's clang 14 and ASan + UBSan (build-fuzz/). The seeds of fuzz/corpus/<target>/
# are read, never written: new inputs go to build-fuzz/corpus/<target>/, findings to
# build-fuzz/artifacts/<target>/ (crash-*, leak-*, timeout-*, oom-*). A finding is fixed and its
# input copied to fuzz/regressions/<target>/, where ctest's FuzzCorpus tests replay it.
# Usage: bench/fuzz.sh [SECONDS=600] [TARGET...]     Env: PARALLEL (2 targets at once)
# Prints per target: seconds, executions, executions/s, coverage (edges), corpus size, findings.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT"
SECONDS_EACH=${1:-600}
shift || true
TARGETS=${*:-ply obj bop_json results_csv image prior_output}
PARALLEL=${PARALLEL:-2}
B=build-fuzz
if ! command -v clang++-14 >/dev/null || [[ ! -f /usr/lib/llvm-14/lib/clang/14.0.6/lib/linux/libclang_rt.fuzzer-x86_64.a ]]; then
  sudo_cmd=(); [[ $(id -u) == 0 ]] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends clang-14 libclang-rt-14-dev >/dev/null
fi
flags="-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined"
CC=clang-14 CXX=clang++-14 cmake -S . -B $B -DHIPPO_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g -fno-omit-frame-pointer $flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
bins=()
for t in $TARGETS; do bins+=("fuzz_$t"); done
cmake --build $B -j2 --target "${bins[@]}" >$B/build.log 2>&1 || { tail -30 $B/build.log >&2; exit 1; }

run_one() {  # target
  local t=$1
  mkdir -p "$B/corpus/$t" "$B/artifacts/$t" "$B/logs"
  local start=$(date +%s)
  # -timeout: an input taking 10 s is a hang; -rss_limit_mb / -malloc_limit_mb: one allocation
  # of 1 GiB from a small file is a memory bug, not a big input.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$B/fuzz_$t" -max_total_time="$SECONDS_EACH" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$B/artifacts/$t/" \
    "$B/corpus/$t" "fuzz/corpus/$t" >"$B/logs/$t.log" 2>&1 || true
  echo $(($(date +%s) - start)) >"$B/logs/$t.secs"
}
export -f run_one
export B SECONDS_EACH
printf '%s\n' $TARGETS | xargs -P "$PARALLEL" -I{} bash -c 'run_one {}'

printf '%-14s %8s %12s %8s %8s %8s %s\n' target seconds execs exec/s edges corpus findings
for t in $TARGETS; do
  log=$B/logs/$t.log
  stat() { grep -o "stat::$1: *[0-9]*" "$log" | tail -1 | grep -o '[0-9]*$' || echo 0; }
  execs=$(stat number_of_executed_units)
  secs=$(cat "$B/logs/$t.secs")  # shorter than SECONDS when a finding stopped the run
  edges=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || echo 0)
  corpus=$(find "$B/corpus/$t" -type f | wc -l)
  findings=$(find "$B/artifacts/$t" -type f | wc -l)
  printf '%-14s %8s %12s %8s %8s %8s %s\n' "$t" "$secs" "$execs" "$((execs / (secs > 0 ? secs : 1)))" \
    "$edges" "$corpus" "$findings"
done
