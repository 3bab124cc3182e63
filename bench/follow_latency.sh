#!/usr/bin/env bash
# `hippo track --follow --stream-poses` behind a 30 fps camera driver (issue 21): latency from a
# frame's files being complete to its pose line, idle and beside LOAD busy processes, every frame
# tracked and with --latest (frames that queued up are skipped).
# Usage: bench/follow_latency.sh [OUT=/tmp/follow_bench]   Env: HIPPO, FRAMES (300), LOADS ("0 1")
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
H=${HIPPO:-$ROOT/build/hippo}
OUT=${1:-/tmp/follow_bench}
FRAMES=${FRAMES:-300}
mkdir -p "$OUT"
if [[ ! -d $OUT/fp ]]; then
  "$H" synth --trajectory handheld --frames "$FRAMES" --noise --out "$OUT/bop" >/dev/null
  "$H" convert --scene "$OUT/bop" --to foundationpose --out "$OUT/fp" >/dev/null
fi
for load in ${LOADS:-0 1}; do
  /usr/bin/python3 "$ROOT/bench/follow_latency.py" "$H" "$OUT/fp" "$OUT/live" --fps 30 --load "$load"
  /usr/bin/python3 "$ROOT/bench/follow_latency.py" "$H" "$OUT/fp" "$OUT/live" --fps 30 --load "$load" --latest
done
