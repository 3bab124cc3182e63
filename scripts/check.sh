#!/usr/bin/env bash
# Extra checks beyond the README's test command (issue 20).
#   scripts/check.sh sanitize [asan|tsan|both]   (default both)
# asan: an ASan + UBSan build (build-asan/) running the whole ctest suite but the Python tests
#       (Debian's Python is not built with ASan; the module would need libasan preloaded).
# tsan: a TSan build (build-tsan/) running the threaded paths: the pipeline with background
#       updates and swaps, registration's parallel hypotheses, the tracker's adaptive team, on
#       OMP_NUM_THREADS=1 for the tests (libgomp is not TSan-instrumented, so OpenMP's own barriers
#       would be reported; the std::thread update worker against the tracker is what TSan checks).
#       TrackTracker.SamePosesOnAnyTeamSize is left out: it asks for a team of two, and TSan then
#       reports the reads of a parallel loop against the writes after libgomp's join (seen: a false
#       positive, the barrier is not instrumented).
# Any sanitizer report fails the run (halt_on_error / exitcode), so "passed" means zero reports.
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-}
kind=${2:-both}
[[ $what == sanitize ]] || { echo "usage: scripts/check.sh sanitize [asan|tsan|both]" >&2; exit 2; }
bash scripts/setup.sh >/dev/null  # packages and the normal build (clang-free: gcc's sanitizers)
sanitized_build() {  # dir flags
  local dir=$1 flags=$2
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g -fno-omit-frame-pointer $flags" \
    -DCMAKE_EXE_LINKER_FLAGS="$flags" -DCMAKE_SHARED_LINKER_FLAGS="$flags" >/dev/null
  cmake --build "$dir" -j2 --target hippo hippo_tests >"$dir.log" 2>&1 ||
    { tail -40 "$dir.log" >&2; exit 1; }
}
if [[ $kind == asan || $kind == both ]]; then
  sanitized_build build-asan "-fsanitize=address,undefined -fno-sanitize-recover=undefined"
  # Leak checking off: Open3D and libgomp keep process-lifetime allocations.
  ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure -j2 -E '^(python_tests|layering)$'
fi
if [[ $kind == tsan || $kind == both ]]; then
  sanitized_build build-tsan "-fsanitize=thread"
  TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 OMP_NUM_THREADS=1 \
    ctest --test-dir build-tsan --output-on-failure -j2 -R '^(Pipeline|CliTrack|AdaptiveTeam|TrackRegister\.(Demo|Empty))'
fi
