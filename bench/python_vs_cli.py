#!/usr/bin/python3
"""Speed of a run from Python against the CLI on the same scene (issue 6).

Frame reading differs (stb in the CLI, PIL here: ≈ 12 vs 19 ms per frame),
and with updates on, the reading time changes how much CPU the update worker
gets, so two comparisons isolate the bindings:
  1. --no-update: the whole pipeline without reading (CLI loop_s − Σ(load_ms +
     mask_ms), Python start/track on preloaded frames);
  2. updates on (swaps 30 frames after start, same meshes on both sides): the
     tracker's own time, Σ track_ms.
Usage: bench/python_vs_cli.py SCENE [REPEATS]
"""
import json
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "examples"))
import numpy as np  # noqa: E402

import hippo  # noqa: E402
import track_sequence as ts  # noqa: E402

scene = sys.argv[1]
repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 3
cli = os.environ.get("HIPPO", os.path.join(HERE, "..", "build", "hippo"))
cameras, gt = ts.load_scene(scene)
frames = {i: ts.read_frame(scene, i, cameras[i]) for i in sorted(cameras)}
masks = {i: ts.read_mask(scene, i, gt, 1) for i in sorted(cameras)}


def run_cli(extra):
    with tempfile.TemporaryDirectory() as d:
        out = json.loads(subprocess.run([cli, "track", "--quiet", "--no-report", "--scene", scene, "--out",
                                         os.path.join(d, "o")] + extra, check=True, capture_output=True).stdout)
        t = json.load(open(os.path.join(d, "o", "timings.json")))
        io_s = sum(f["load_ms"] + f["mask_ms"] for f in t["frames"]) / 1000
        return out["loop_s"] - io_s, sum(f["track_ms"] for f in t["frames"]) / 1000


def run_py(opts):
    t0 = time.perf_counter()
    p = hippo.Pipeline(opts)
    track_s = 0.0
    for i in sorted(frames):
        m = masks[i] if masks[i] is not None and np.count_nonzero(masks[i]) >= 100 else None
        if not p.started:
            if m is not None:
                p.start(frames[i], m)
            continue
        track_s += p.track(frames[i], m).track_ms / 1000
    p.finish()
    return time.perf_counter() - t0, track_s


no_update = hippo.PipelineOptions()
no_update.updates = False
with_update = hippo.PipelineOptions()
with_update.swap_after_frames = 30
ratios = {"no_update_total": [], "updates_track": []}
for r in range(repeats):
    c_total, _ = run_cli(["--no-update"])
    p_total, _ = run_py(no_update)
    _, c_track = run_cli(["--swap-after", "30"])
    _, p_track = run_py(with_update)
    ratios["no_update_total"].append(p_total / c_total)
    ratios["updates_track"].append(p_track / c_track)
    print("run %d: no updates: CLI %.3f s, Python %.3f s | with updates, tracker time: CLI %.3f s, Python %.3f s"
          % (r, c_total, p_total, c_track, p_track))
for k, v in ratios.items():
    print("%s: Python/CLI median %.3f (range %.3f-%.3f, %d runs, %d frames)"
          % (k, np.median(v), min(v), max(v), len(v), len(frames)))
