#!/usr/bin/env bash
# Tracking generalisation (issue 18): every textured YCB mesh in ../shared/data plus the YCB-V and
# LINEMOD models painted with `hippo synth --paint` (a procedural colouring that repeats nowhere),
# each on a noisy `synth orbit` at 1.2, 3.4 and 6.8 degrees per frame (300, 106, 53 frames) and a
# noisy 120-frame `synth handheld`. Per sequence: `hippo bench track` (hippo with the GT mesh next to
# Open3D's point-to-plane ICP from the previous pose, observed cloud -> model samples, same frames)
# and model-free `hippo track` (builtin prior, dataset masks; MASKS="gt tabletop" adds the tabletop
# segmenter). The objects are split by the parity of their id (YCB number, BOP obj id): choose
# thresholds and defaults on the even half, report both. Prints every row, then per half and
# sequence the median and worst ADD AUC of each method and how often hippo >= ICP.
# Usage: bench/generalisation.sh [OUT=/tmp/generalisation]
#   Env: HIPPO, HIPPO_DATA_DIR, SEQS ("orbit1.2 orbit3.4 orbit6.8 handheld"; also side3.4, the
#        3.4 deg orbit of the object lying on a side), MASKS ("gt"),
#        OBJECTS (default: all, e.g. "ycb:005_tomato_soup_can ycbv:1 lm:5"), GT_BENCH (1; 0 skips the
#        GT-mesh and ICP runs), GT_ARGS (more `hippo bench track` arguments for hippo's side, e.g.
#        "--color-fine-weight 0.5"), TRACK_ARGS (more `hippo track` arguments, e.g. "--swap-after 10 --threads 1")
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
H=${HIPPO:-$ROOT/build/hippo}
DATA=${HIPPO_DATA_DIR:-$ROOT/../shared/data}
OUT=${1:-/tmp/generalisation}
SEQS=${SEQS:-"orbit1.2 orbit3.4 orbit6.8 handheld"}
MASKS=${MASKS:-gt}
source "$ROOT/bench/objects.sh"
mkdir -p "$OUT"
for o in $OBJECTS; do
  object_mesh "$o"
  for seq in $SEQS; do
    case $seq in
      orbit1.2) traj=(--trajectory orbit --frames 300) ;;
      orbit3.4) traj=(--trajectory orbit --frames 106) ;;
      orbit6.8) traj=(--trajectory orbit --frames 53) ;;
      handheld) traj=(--trajectory handheld --frames 120) ;;
      side3.4) traj=(--trajectory orbit --frames 106 --pose side) ;;  # lying on a side
      *) echo "unknown sequence $seq" >&2; exit 2 ;;
    esac
    d=$OUT/${set_}_$name/$seq
    mkdir -p "$d"
    [[ -d $d/scene ]] || "$H" synth "${mesh[@]}" "${traj[@]}" --noise --out "$d/scene" >/dev/null ||
      { echo "$o $seq: synth failed" >&2; continue; }
    echo "$id" >"$d/id"
    # shellcheck disable=SC2086
    [[ ${GT_BENCH:-1} == 0 ]] ||
      "$H" bench track --scene "$d/scene" ${GT_ARGS:-} >"$d/bench_track.json" 2>/dev/null || echo "$o $seq: bench track exit $?" >&2
    for m in $MASKS; do
      rm -rf "$d/free_$m"
      # shellcheck disable=SC2086
      "$H" track --scene "$d/scene" --mask "$m" --quiet --no-report ${TRACK_ARGS:-} --out "$d/free_$m" >/dev/null 2>&1 ||
        [[ $? == 4 ]] || echo "$o $seq: track --mask $m exit $?" >&2
    done
  done
done
/usr/bin/python3 - "$OUT" "$SEQS" "$MASKS" <<'PY'
import json, os, statistics as st, sys
out, seqs, masks = sys.argv[1], sys.argv[2].split(), sys.argv[3].split()
rows = []
for obj in sorted(os.listdir(out)):
    for seq in seqs:
        d = os.path.join(out, obj, seq)
        if not os.path.exists(os.path.join(d, "id")):
            continue
        r = {"obj": obj, "seq": seq, "half": "even" if int(open(os.path.join(d, "id")).read()) % 2 == 0 else "odd"}
        try:
            j = json.load(open(os.path.join(d, "bench_track.json")))
            r["hippo"], r["icp"] = j["hippo"]["add_auc"], j["open3d_icp"]["add_auc"]
            r["hippo_s"], r["icp_s"] = j["hippo"]["adds_auc"], j["open3d_icp"]["adds_auc"]
        except Exception:
            pass
        for m in masks:
            f = os.path.join(d, "free_" + m, "summary.json")
            if os.path.exists(f):
                s = json.load(open(f))
                r["free_" + m], r["free_s_" + m] = s.get("add_auc", 0.0), s.get("adds_auc", 0.0)
        rows.append(r)
g = lambda r, k: "%.1f" % r[k] if k in r else "failed"
print("| object | half | sequence | hippo GT ADD / ADD-S | ICP ADD / ADD-S | " + " | ".join("model-free (%s) ADD / ADD-S" % m for m in masks) + " |")
print("|---|---|---|---|---|" + "---|" * len(masks))
for r in rows:
    print("| %s | %s | %s | %s / %s | %s / %s | %s |" % (r["obj"], r["half"], r["seq"], g(r, "hippo"), g(r, "hippo_s"),
          g(r, "icp"), g(r, "icp_s"), " | ".join("%s / %s" % (g(r, "free_" + m), g(r, "free_s_" + m)) for m in masks)))
print()
print("| half | sequence | n | hippo GT ADD median / worst | ICP median / worst | hippo >= ICP | " +
      " | ".join("model-free (%s) median / worst" % m for m in masks) + " |")
print("|---|---|---|---|---|---|" + "---|" * len(masks))
for half in ("even", "odd"):
    for seq in seqs:
        rs = [r for r in rows if r["half"] == half and r["seq"] == seq]
        if not rs:
            continue
        col = lambda k: [r.get(k, 0.0) for r in rs]  # a failed run counts as 0
        mw = lambda v: "%.1f / %.1f" % (st.median(v), min(v))
        wins = sum(r.get("hippo", 0) >= r.get("icp", 0) for r in rs)
        print("| %s | %s | %d | %s | %s | %d / %d | %s |" % (half, seq, len(rs), mw(col("hippo")), mw(col("icp")), wins,
              len(rs), " | ".join(mw(col("free_" + m)) for m in masks)))
PY
