#!/usr/bin/env bash
# Occlusion and recovery (issue 18): a board slides across the line of sight (`hippo synth
# --occluder-start/--occluder-frames`) during a noisy handheld sequence of a box, a can and a bottle
# (YCB 003, 005, 006 from ../shared, or MESHES). Each is tracked with its GT mesh (`track-only --init
# gt`, with and without the dataset masks) and model-free (`hippo track`, dataset masks). Prints per
# run: frames fully hidden, ADD / ADD-S AUC, ADD and ADD-S [mm] on the last frame before the board
# arrives, and on the 1st, 3rd and 10th frame after the object is half visible again.
# Usage: bench/occlusion.sh [OUT=/tmp/occlusion]   Env: HIPPO, HIPPO_DATA_DIR, FRAMES (90), START (30), CROSS (40)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
H=${HIPPO:-$ROOT/build/hippo}
DATA=${HIPPO_DATA_DIR:-$ROOT/../shared/data}
OUT=${1:-/tmp/occlusion}
FRAMES=${FRAMES:-90}
START=${START:-30}
CROSS=${CROSS:-40}
MESHES=${MESHES:-"003_cracker_box 005_tomato_soup_can 006_mustard_bottle"}
mkdir -p "$OUT"
for m in $MESHES; do
  obj=$(ls "$DATA/ycb_textured/$m"/*.obj 2>/dev/null | head -1)
  [[ -f $obj ]] || { echo "$m: no OBJ in $DATA/ycb_textured/$m (set HIPPO_DATA_DIR)" >&2; continue; }
  s=$OUT/$m/scene
  [[ -d $s ]] || "$H" synth --mesh "$obj" --trajectory handheld --frames "$FRAMES" --noise \
    --occluder-start "$START" --occluder-frames "$CROSS" --out "$s" >/dev/null
  rm -rf "$OUT/$m/gt" "$OUT/$m/gt_mask" "$OUT/$m/free"
  "$H" track-only --scene "$s" --init gt --out "$OUT/$m/gt" >/dev/null || echo "$m gt: exit $?" >&2
  "$H" track-only --scene "$s" --init gt --gt-mask --out "$OUT/$m/gt_mask" >/dev/null || echo "$m gt_mask: exit $?" >&2
  # exit 4: some frames lost (the hidden ones, as they should be)
  "$H" track --scene "$s" --quiet --no-report --out "$OUT/$m/free" >/dev/null || [[ $? == 4 ]] || echo "$m free: exit $?" >&2
  for r in gt gt_mask free; do
    [[ -f $OUT/$m/$r/poses.csv ]] || continue
    align=(); [[ $r == free ]] && align=(--align-first-frame)
    "$H" eval poses --scene "$s" --results "$OUT/$m/$r/poses.csv" --per-frame "${align[@]}" >"$OUT/$m/$r/eval.json"
  done
done
/usr/bin/python3 - "$OUT" "$MESHES" "$START" <<'PY'
import json, os, sys
out, meshes, start = sys.argv[1], sys.argv[2].split(), int(sys.argv[3])
print("| object | tracking | frames fully hidden | ADD / ADD-S AUC | before the board | +1 | +3 | +10 (ADD / ADD-S mm after half visible again) |")
print("|---|---|---|---|---|---|---|---|")
for m in meshes:
    info_f = os.path.join(out, m, "scene", "scene_gt_info.json")
    if not os.path.exists(info_f):
        continue
    vis = {int(k): v[0]["visib_fract"] for k, v in json.load(open(info_f)).items()}
    hidden = [k for k in sorted(vis) if vis[k] == 0]
    back = next((k for k in sorted(vis) if hidden and k > hidden[-1] and vis[k] >= 0.5), None)
    for r, name in (("gt", "GT mesh"), ("gt_mask", "GT mesh + masks"), ("free", "model-free")):
        f = os.path.join(out, m, r, "eval.json")
        if not os.path.exists(f):
            print("| %s | %s | %d | failed (no poses) | | | | |" % (m, name, len(hidden)))
            continue
        e = json.load(open(f))
        by = {x["im_id"]: x for x in e["frames"]}
        ok = lambda k: k in by and by[k]["add_mm"] is not None and by[k]["add_mm"] >= 0
        cell = lambda k: "%.0f / %.0f" % (by[k]["add_mm"], by[k]["adds_mm"]) if ok(k) else "lost"
        after = [cell(back + d - 1) if back is not None else "-" for d in (1, 3, 10)]
        print("| %s | %s | %d | %.1f / %.1f | %s | %s | %s | %s |" % (
            m, name, len(hidden), e["add_auc"], e["adds_auc"], cell(start - 1), *after))
PY
