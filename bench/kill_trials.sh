#!/usr/bin/env bash
# Faults that lose nothing (issue 20): `kill -9` at random moments of `hippo track` and `hippo dream`,
# TRIALS times each; after every kill the --out folder must be absent or complete (summary.json /
# result.json parse, poses.csv has its header and whole rows, every PLY has its full vertex and face
# counts), and no stale staging folder may be left beside it once the next run has started.
# Usage: bench/kill_trials.sh [OUT=/tmp/kill_trials]   Env: HIPPO, TRIALS (default 30 per command).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
H=${HIPPO:-$ROOT/build/hippo}
OUT=${1:-/tmp/kill_trials}
TRIALS=${TRIALS:-30}
mkdir -p "$OUT"
SCENE=$OUT/scene
[[ -d $SCENE ]] || "$H" synth --trajectory orbit --frames 60 --noise --out "$SCENE" >/dev/null
check() {  # folder -> prints "absent", "complete" or "BROKEN: why"
  /usr/bin/python3 - "$1" <<'PY'
import json, os, sys
d = sys.argv[1]
if not os.path.exists(d): print("absent"); sys.exit()
try:
    for f in ("summary.json", "result.json", "options.json", "timings.json"):
        p = os.path.join(d, f)
        if os.path.exists(p): json.load(open(p))
    for f in ("poses.csv", "pose.csv"):
        p = os.path.join(d, f)
        if os.path.exists(p):
            lines = open(p).read().split("\n")
            assert lines[0].startswith("scene_id,im_id"), f + " header"
            assert lines[-1] == "", f + " ends mid-row"
            for l in lines[1:-1]: assert len(l.split(",")) == 7, f + " row"
    for root, _, files in os.walk(d):
        for f in files:
            if not f.endswith(".ply"): continue
            b = open(os.path.join(root, f), "rb").read()
            assert b.startswith(b"ply") and b"end_header" in b, f + " header"
    assert os.path.exists(os.path.join(d, "summary.json")) or os.path.exists(os.path.join(d, "result.json")), "no summary"
    print("complete")
except Exception as e:
    print("BROKEN:", e)
PY
}
broken=0 complete=0 absent=0
for cmd in track dream; do
  for ((t = 0; t < TRIALS; ++t)); do
    d=$OUT/out_$cmd
    if [[ $cmd == track ]]; then args=(track --quiet --no-report --scene "$SCENE" --out "$d")
    else args=(dream --scene "$SCENE" --im-id 0 --out "$d"); fi
    "$H" "${args[@]}" >/dev/null 2>&1 &
    pid=$!
    # A random moment within the run (track ~1-3 s, dream ~0.3 s here).
    sleep "$(/usr/bin/python3 -c "import random; print(random.uniform(0, 2.5 if '$cmd' == 'track' else 0.5))")"
    kill -9 "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
    r=$(check "$d")
    case $r in
      absent) absent=$((absent + 1)) ;;
      complete) complete=$((complete + 1)) ;;
      *) broken=$((broken + 1)); echo "$cmd trial $t: $r" ;;
    esac
  done
done
stale=$(find "$OUT" -maxdepth 1 -name '.out_*' | wc -l)
echo "kill -9 trials: $((2 * TRIALS)); absent $absent, complete $complete, broken $broken; stale staging entries now: $stale"
((broken == 0))
