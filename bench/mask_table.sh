#!/usr/bin/env bash
# Masks side by side (issue 21): `hippo track` (builtin prior) on the noisy `synth orbit` of each YCB
# mesh in ../shared/data with the dataset's mask in every frame (--mask gt), the start frame's only
# (--mask first: later frames give the tracker no mask, keyframes are cut out by the render), and the
# tabletop segmenter (--mask tabletop). Prints ADD / ADD-S AUC (first-frame aligned) per object.
# Usage: bench/mask_table.sh [OUT=/tmp/mask_bench]   Env: HIPPO, HIPPO_DATA_DIR, FRAMES (120), MASKS
set -euo pipefail
FRAMES=${FRAMES:-120}
MASKS=${MASKS:-"gt first tabletop"}
source "$(dirname "$0")/orbit_scenes.sh"
for name in "${NAMES[@]}"; do
  for m in $MASKS; do
    d=$OUT/$name/mask_$m
    [[ -f $d.exit ]] && continue
    code=0
    "$H" track --quiet --scene "$OUT/$name/scene" --mask "$m" --no-report --out "$d" >/dev/null \
        2>"$d.stderr" || code=$?
    echo "$code" >"$d.exit"
  done
done
/usr/bin/python3 - "$OUT" $MASKS <<'PY'
import json, os, sys, statistics as st
out, masks = sys.argv[1], sys.argv[2:]
print("| object | " + " | ".join("%s ADD / ADD-S" % m for m in masks) + " |")
print("|---|" + "---|" * len(masks))
cols = {m: [] for m in masks}
for name in sorted(os.listdir(out)):
    row = []
    for m in masks:
        d = os.path.join(out, name, "mask_" + m)
        if not os.path.exists(os.path.join(d, "summary.json")):
            row.append("exit %s" % open(d + ".exit").read().strip() if os.path.exists(d + ".exit") else "-")
            continue
        s = json.load(open(os.path.join(d, "summary.json")))
        a, b = s.get("add_auc", float("nan")), s.get("adds_auc", float("nan"))
        cols[m].append((a, b))
        row.append("%.1f / %.1f" % (a, b))
    if any(r != "-" for r in row): print("| %s | %s |" % (name, " | ".join(row)))
med = lambda v, i: st.median(x[i] for x in v) if v else float("nan")
print("| **median** | " + " | ".join("%.1f / %.1f" % (med(cols[m], 0), med(cols[m], 1)) for m in masks) + " |")
print("| **worst** | " + " | ".join("%.1f / %.1f" % (min((x[0] for x in cols[m]), default=float("nan")),
                                                    min((x[1] for x in cols[m]), default=float("nan"))) for m in masks) + " |")
PY
