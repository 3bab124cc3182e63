#!/usr/bin/env bash
# Fingerprints of hippo's outputs, for refactors that must not change behaviour: the demo scene, then
# `hippo track --swap-after K` (reproducible to the bit) on it and on the orbit scene of each YCB mesh
# (bench/orbit_scenes.sh). Prints one md5 per output: poses.csv without its time column, mesh_final.ply,
# meshes/prior.ply and summary.json without its timing and memory fields. Run it with two builds and
# diff the listings.
# Usage: bench/output_md5.sh [OUT=/tmp/output_md5]   Env: HIPPO (binary), FRAMES (default 120), VIEWS
# (default 36), SWAP_AFTER (default 5), TAG (run folder prefix, default run: a second build can
# reuse the first one's OUT and its scenes with TAG=new), HIPPO_DATA_DIR.
set -euo pipefail
FRAMES=${FRAMES:-120}
VIEWS=${VIEWS:-36}
SWAP_AFTER=${SWAP_AFTER:-5}
TAG=${TAG:-run}
source "$(dirname "$0")/orbit_scenes.sh"
(cd "$OUT" && "$H" demo --out "${TAG}_demo_out" >/dev/null 2>&1) || { echo "demo failed" >&2; exit 1; }
runs=(demo:"$OUT/${TAG}_demo_out/scene")
for name in "${NAMES[@]}"; do runs+=("$name:$OUT/$name/scene"); done
fingerprint() {  # dir label
  local d=$1 l=$2
  echo "$l poses.csv $(cut -d, -f1-6 "$d/poses.csv" | md5sum | cut -c1-32)"
  for f in mesh_final.ply meshes/prior.ply; do echo "$l $f $(md5sum <"$d/$f" | cut -c1-32)"; done
  echo "$l summary.json $(/usr/bin/python3 -c '
import json, sys
s = json.load(open(sys.argv[1]))
for k in ("first_mesh_ms", "peak_rss_mib", "track_fps", "track_ms_median", "wait_ms_total", "loop_s"):
    s.pop(k, None)
print(json.dumps(s, sort_keys=True))' "$d/summary.json" | md5sum | cut -c1-32)"
}
echo "demo scene $(cd "$OUT/${TAG}_demo_out/scene" && find . -type f | sort | xargs md5sum | md5sum | cut -c1-32)"
for r in "${runs[@]}"; do
  name=${r%%:*} scene=${r#*:} d="$OUT/${TAG}_$name"
  rm -rf "$d"
  code=0
  "$H" track --quiet --scene "$scene" --viewpoints "$VIEWS" --swap-after "$SWAP_AFTER" --no-report \
      --out "$d" >/dev/null || code=$?
  echo "$name exit $code"
  [[ -f $d/poses.csv ]] && fingerprint "$d" "$name"
done
