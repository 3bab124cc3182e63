#!/usr/bin/env bash
# Tracking under CPU load (issue 20): `hippo track-only` (GT mesh) on one scene, alone and beside N
# CPU-bound competitors (busy shell loops), with the tracker's threads chosen per frame (--threads 0,
# the default), fixed to all cores (--threads $(nproc)) and fixed to one (--threads 1); every
# setting REPEATS times, interleaved, in the same run. With HIPPO_OLD set, that build runs too
# (default threading and OMP_NUM_THREADS=1), for the ratio to the previous build.
# Prints per frame medians, means and 90th percentiles [ms] and the ratio of each median to the
# one-thread median under the same load.
# Usage: bench/load_table.sh [SCENE] [OUT=/tmp/load_bench]
#   SCENE default: a noisy 120-frame orbit of the demo box made with `hippo synth` in OUT.
#   Env: HIPPO, HIPPO_OLD, LOADS ("0 1 2 4"), REPEATS (2).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
H=${HIPPO:-$ROOT/build/hippo}
OUT=${2:-/tmp/load_bench}
LOADS=${LOADS:-"0 1 2 4"}
REPEATS=${REPEATS:-2}
mkdir -p "$OUT"
SCENE=${1:-$OUT/scene}
[[ -d $SCENE ]] || "$H" synth --trajectory orbit --frames 120 --noise --out "$SCENE" >/dev/null
cores=$(nproc)
run() {  # label binary env... -- args
  local label=$1 bin=$2; shift 2
  local envs=()
  while [[ $1 != -- ]]; do envs+=("$1"); shift; done
  shift
  local d="$OUT/runs/$label"
  rm -rf "$d"
  if env "${envs[@]}" "$bin" track-only --scene "$SCENE" "$@" --out "$d" >/dev/null; then
    echo "$label"
  else
    echo "$label FAILED" >&2
  fi
}
rows=()
for load in $LOADS; do
  pids=()
  for ((i = 0; i < load; ++i)); do (while :; do :; done) & pids+=($!); done
  sleep 1
  for ((r = 0; r < REPEATS; ++r)); do
    rows+=("$(run "n${load}_adaptive_$r" "$H" X=1 -- --threads 0)")
    rows+=("$(run "n${load}_all_$r" "$H" X=1 -- --threads "$cores")")
    rows+=("$(run "n${load}_one_$r" "$H" X=1 -- --threads 1)")
    if [[ -n ${HIPPO_OLD:-} ]]; then
      rows+=("$(run "n${load}_old_$r" "$HIPPO_OLD" X=1 --)")
      rows+=("$(run "n${load}_oldone_$r" "$HIPPO_OLD" OMP_NUM_THREADS=1 --)")
    fi
  done
  ((${#pids[@]})) && kill "${pids[@]}"
  wait 2>/dev/null || true
done
/usr/bin/python3 - "$OUT/runs" "$LOADS" <<'PY'
import json, os, statistics as st, sys
runs, loads = sys.argv[1], sys.argv[2].split()
def frames(label):
    out = []
    for d in sorted(os.listdir(runs)):
        if d.rsplit("_", 1)[0] == label:
            out += json.load(open(os.path.join(runs, d, "timings.json")))["per_frame_ms"]
    return out
print("| competitors | setting | median ms | mean ms | p90 ms | median / one thread |")
print("|---|---|---|---|---|---|")
for n in loads:
    one = frames("n%s_one" % n)
    for s in ("adaptive", "all", "one", "old", "oldone"):
        t = frames("n%s_%s" % (n, s))
        if not t: continue
        t.sort()
        print("| %s | %s | %.2f | %.2f | %.2f | %.2f |" % (n, s, st.median(t), st.mean(t),
              t[int(0.9 * len(t))], st.median(t) / st.median(one)))
PY
