#!/usr/bin/env bash
# The update worker's threads (issue 20): `hippo track` (model-free, mesh updates on) on a noisy
# 120-frame orbit, frames handed over at 30 Hz (--camera-fps 30, so updates overlap frames as they
# would live), alone and beside N CPU-bound competitors, with the worker on one OpenMP thread
# (--update-threads 1, the default) and on all (--update-threads 0); REPEATS times, interleaved.
# Prints per setting: the median tracking time of frames tracked while an update ran and of the
# others [ms], and the median update time [ms] (the sum of its steps: FPS, replacement, meshing).
# Usage: bench/update_threads.sh [SCENE] [OUT=/tmp/update_threads]   Env: HIPPO, LOADS ("0 4"), REPEATS (2)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
H=${HIPPO:-$ROOT/build/hippo}
OUT=${2:-/tmp/update_threads}
LOADS=${LOADS:-"0 4"}
REPEATS=${REPEATS:-2}
mkdir -p "$OUT"
SCENE=${1:-$OUT/scene}
[[ -d $SCENE ]] || "$H" synth --trajectory orbit --frames 120 --noise --out "$SCENE" >/dev/null
for load in $LOADS; do
  pids=()
  for ((i = 0; i < load; ++i)); do (while :; do :; done) & pids+=($!); done
  sleep 1
  for ((r = 0; r < REPEATS; ++r)); do
    for t in 1 0; do
      d="$OUT/runs/n${load}_t${t}_$r"
      rm -rf "$d"
      "$H" track --scene "$SCENE" --quiet --no-report --camera-fps 30 --update-threads "$t" --out "$d" \
        >/dev/null || echo "n${load}_t${t}_$r: exit $? (kept as a row if it wrote timings.json)" >&2
    done
  done
  ((${#pids[@]})) && kill "${pids[@]}"
  wait 2>/dev/null || true
done
/usr/bin/python3 - "$OUT/runs" "$LOADS" "$REPEATS" <<'PY'
import json, os, statistics as st, sys
runs, loads, repeats = sys.argv[1], sys.argv[2].split(), int(sys.argv[3])
print("| competitors | update threads | runs | median track ms, update running | median track ms, otherwise | median update ms (fps + replace + mesh) |")
print("|---|---|---|---|---|---|")
for n in loads:
    for t in ("1", "0"):
        during, other, upd, ok = [], [], [], 0
        for r in range(repeats):
            f = os.path.join(runs, "n%s_t%s_%d" % (n, t, r), "timings.json")
            if not os.path.exists(f):
                continue
            ok += 1
            j = json.load(open(f))
            spans = [(u["started_frame_index"], u["swapped_frame_index"]) for u in j["updates"]]
            upd += [sum(u["steps_ms"].values()) for u in j["updates"]]
            for i, fr in enumerate(j["frames"]):
                if fr["status"] in ("not_started", "frame_unreadable"):
                    continue
                (during if any(a <= i < b for a, b in spans) else other).append(fr["track_ms"])
        med = lambda v: st.median(v) if v else float("nan")
        print("| %s | %s | %d/%d | %.2f (%d frames) | %.2f | %.0f |" % (
            n, "all" if t == "0" else t, ok, repeats, med(during), len(during), med(other), med(upd)))
PY
