#!/usr/bin/env bash
# Tracking table of issue 4: `hippo synth orbit` (300 frames, D435-like noise) of each YCB mesh in
# ../shared/data, then `hippo bench track` (GT first pose, dataset masks, the scene's model) against
# two Open3D 0.16 point-to-plane ICP recipes in the same run. Prints a markdown table.
# Usage: bench/track_table.sh [OUT=/tmp/pipeline_bench]   Env: HIPPO, HIPPO_DATA_DIR, FRAMES.
set -euo pipefail
source "$(dirname "$0")/orbit_scenes.sh"
for name in "${NAMES[@]}"; do
  "$H" bench track --scene "$OUT/$name/scene" --obj-id 1 > "$OUT/$name/bench_track.json"
done
/usr/bin/python3 - "$OUT" <<'PY'
import json, os, sys
out = sys.argv[1]
print("| object | hippo ADD / ADD-S, ms | ICP observed→model ADD / ADD-S, ms | ICP model→observed ADD / ADD-S, ms | speed-up vs the two | culled |")
print("|---|---|---|---|---|---|")
for name in sorted(os.listdir(out)):
    p = os.path.join(out, name, "bench_track.json")
    if not os.path.exists(p): continue
    j = json.load(open(p))
    f = lambda k: "%.2f / %.2f, %.1f" % (j[k]["add_auc"], j[k]["adds_auc"], j[k]["median_ms"])
    print("| %s | %s | %s | %s | %.1f× / %.1f× | %s |" % (name, f("hippo"), f("open3d_icp"), f("open3d_icp_observed_target"),
          j["speedup"], j["speedup_vs_observed_target"], "yes" if j["hippo"]["back_face_culling"] else "no"))
PY
