#!/usr/bin/env bash
# End-to-end table of issue 5: `hippo synth orbit` (300 frames, D435-like noise) of each YCB mesh in
# ../shared/data, then `hippo track` (builtin prior, dataset masks) with 1 / 25 / 36 / 64 viewpoints.
# Prints a markdown table: ADD / ADD-S AUC (first-frame aligned), final and prior Chamfer x1e3,
# tracking fps overall and while an update runs, updates, peak RSS.
# Usage: bench/pipeline_table.sh [OUT=/tmp/pipeline_bench]   Env: HIPPO, HIPPO_DATA_DIR, FRAMES, VIEWS,
# CAMERA_FPS (hand frames over at most at this rate, as a live camera would; default 0 = as fast as tracking),
# TRACK_ARGS (more `hippo track` options, e.g. "--update-mode carve"; give each its own OUT).
set -euo pipefail
VIEWS=${VIEWS:-"1 25 36 64"}
CAMERA_FPS=${CAMERA_FPS:-0}
source "$(dirname "$0")/orbit_scenes.sh"
for name in "${NAMES[@]}"; do
  for v in $VIEWS; do
    # A failed run stays in the table: its exit code is kept beside the outputs.
    if [[ ! -f $OUT/$name/v$v.exit ]]; then
      code=0
      # shellcheck disable=SC2086
      "$H" track --quiet --camera-fps "$CAMERA_FPS" --scene "$OUT/$name/scene" --viewpoints "$v" ${TRACK_ARGS:-} \
          --report-every 50 --out "$OUT/$name/v$v" >/dev/null 2>"$OUT/$name/v$v.stderr" || code=$?
      echo "$code" >"$OUT/$name/v$v.exit"
    fi
  done
done
/usr/bin/python3 - "$OUT" $VIEWS <<'PY'
import json, os, sys, statistics as st
out, views = sys.argv[1], sys.argv[2:]
print("| object | N | ADD AUC | ADD-S AUC | CD prior | CD final | RGB error seen, prior -> final | RGB error unseen, prior -> final | fps | fps, no update running | fps, update running | updates | peak RSS MiB | status |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for name in sorted(os.listdir(out)):
    for v in views:
        d = os.path.join(out, name, "v" + v)
        if not os.path.exists(d + ".exit"): continue
        code = open(d + ".exit").read().strip()
        if not os.path.exists(os.path.join(d, "summary.json")):
            err = open(d + ".stderr").read().strip().splitlines() if os.path.exists(d + ".stderr") else []
            print("| %s | %s | - | - | - | - | - | - | - | - | - | - | - | exit %s: %s |" % (
                name, v, code, (err[-1] if err else "no output")[:120].replace("|", "/")))
            continue
        s = json.load(open(os.path.join(d, "summary.json")))
        t = json.load(open(os.path.join(d, "timings.json")))
        frames = [f for f in t["frames"] if f["status"] != "not_started"]
        busy = set()
        for u in t["updates"]:
            busy.update(range(u["started_frame_index"], u["swapped_frame_index"]))
        ms = [f["track_ms"] + f["wait_ms"] for f in frames]
        during = [m for i, m in enumerate(ms) if i in busy]
        idle = [m for i, m in enumerate(ms) if i not in busy]
        fps = lambda x: 1000 / st.mean(x) if x else float("nan")
        # Mean |RGB| error (0..255) of the mesh's vertex colours against the GT surface's, on the side
        # the first frame saw and the rest: the dreamer's colours, then the final (fused) mesh's.
        cp, cf = s.get("color_error_prior", {}), s.get("color_error_final", {})
        col = lambda side: "%.0f -> %.0f" % (cp[side], cf[side]) if cp.get(side, -1) >= 0 and cf.get(side, -1) >= 0 else "-"
        print("| %s | %s | %.2f | %.2f | %.2f | %.2f | %s | %s | %.0f | %.0f | %.0f | %d | %.0f | %s |" % (
            name, v, s.get("add_auc", float("nan")), s.get("adds_auc", float("nan")),
            s.get("cd_x1e3_prior", float("nan")), s.get("cd_x1e3_final", float("nan")), col("seen"), col("unseen"),
            fps(ms), fps(idle), fps(during), s["mesh_updates"], s["peak_rss_mib"],
            s["status"] + ("" if code == "0" else " (exit %s)" % code)))
PY
