#!/usr/bin/env bash
# Soak (issue 20): FRAMES frames through `hippo track` (dreamer, tracking, mesh updates on) in one
# process. The frames are a BASE-frame noisy handheld `hippo synth` sequence replayed cyclically
# (symlinks, so the replay costs no disk; the handheld loop is closed, so the motion stays smooth
# except for the hand's jitter at the wrap). Updates come while the first lap visits new
# viewpoints; later laps revisit them, as a robot watching an object for hours would.
# Reads timings.json, where every frame records the process's RSS, open files and threads
# (util/process.h), and prints: RSS at frame 1,000 and its largest growth after it, open files and
# threads (min/max after frame 10), the median tracking time of the first and the last 1,000
# frames and their ratio, the updates and the frame of the last one, peak RSS with the report.
# Usage: bench/soak.sh [FRAMES=10000] [OUT=/tmp/hippo_soak]    Env: HIPPO, BASE (1000), TRACK_ARGS
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
H=${HIPPO:-$ROOT/build/hippo}
FRAMES=${1:-10000}
OUT=${2:-/tmp/hippo_soak}
BASE=${BASE:-1000}
mkdir -p "$OUT"
[[ -d $OUT/base ]] || "$H" synth --trajectory handheld --frames "$BASE" --noise --out "$OUT/base" >/dev/null
rm -rf "$OUT/replay" "$OUT/run"
/usr/bin/python3 - "$OUT/base" "$OUT/replay" "$FRAMES" <<'PY'
import json, os, sys
base, out, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
load = lambda f: json.load(open(os.path.join(base, f)))
cam, gt = load("scene_camera.json"), load("scene_gt.json")
info = load("scene_gt_info.json") if os.path.exists(os.path.join(base, "scene_gt_info.json")) else None
ids = sorted(int(k) for k in cam)
os.makedirs(out)
os.symlink(os.path.abspath(os.path.join(base, "models")), os.path.join(out, "models"))
for d in ("rgb", "depth", "mask", "mask_visib"):
    os.makedirs(os.path.join(out, d))
files = {d: sorted(os.listdir(os.path.join(base, d))) for d in ("rgb", "depth", "mask", "mask_visib")}
c2, g2, i2 = {}, {}, {}
for k in range(n):
    b = ids[k % len(ids)]
    c2[str(k)], g2[str(k)] = cam[str(b)], gt[str(b)]
    if info is not None:
        i2[str(k)] = info[str(b)]
    for d, names in files.items():
        for name in names:
            if name.startswith("%06d" % b):
                src = os.path.abspath(os.path.join(base, d, name))
                os.symlink(src, os.path.join(out, d, "%06d" % k + name[6:]))
for f, j in (("scene_camera.json", c2), ("scene_gt.json", g2), ("scene_gt_info.json", i2)):
    if j:
        json.dump(j, open(os.path.join(out, f), "w"))
PY
start=$(date +%s)
"$H" track --scene "$OUT/replay" --quiet ${TRACK_ARGS:-} --out "$OUT/run" >/dev/null || echo "hippo track exited $?"
echo "wall time: $(($(date +%s) - start)) s for $FRAMES frames"
/usr/bin/python3 - "$OUT/run" <<'PY'
import json, statistics, sys
d = sys.argv[1]
t = json.load(open(d + "/timings.json"))
s = json.load(open(d + "/summary.json"))
fr = t["frames"]
rss = [f["rss_mib"] for f in fr]
fds = [f["open_files"] for f in fr[10:]]
th = [f["threads_in_process"] for f in fr[10:]]
ms = [f["track_ms"] for f in fr if f["status"] not in ("not_started", "frame_unreadable")]
k = min(1000, len(rss) - 1)
print("frames %d, status %s, with pose %d, lost %d, ADD/ADD-S AUC %.1f / %.1f" % (
    len(fr), s["status"], s["frames_with_pose"], s["frames_lost"], s.get("add_auc", float("nan")),
    s.get("adds_auc", float("nan"))))
print("RSS at frame %d: %.1f MiB; max after it %.1f MiB (growth %+.2f %%); at the last frame %.1f MiB" % (
    k, rss[k], max(rss[k:]), 100 * (max(rss[k:]) / rss[k] - 1), rss[-1]))
print("open files after frame 10: min %d max %d (last 1000: max %d); threads: min %d max %d (first 1000: max %d, last 1000: max %d)" % (
    min(fds), max(fds), max(fds[-1000:]), min(th), max(th), max(th[:1000]), max(th[-1000:])))
a, b = statistics.median(ms[:1000]), statistics.median(ms[-1000:])
print("track_ms median: first 1000 %.2f, last 1000 %.2f, ratio %.3f" % (a, b, b / a))
ups = t["updates"]
print("mesh updates %d, last started at frame %s; peak RSS incl. outputs and report %.1f MiB" % (
    len(ups), ups[-1]["started_frame_index"] if ups else "-", s["peak_rss_mib"]))
PY
