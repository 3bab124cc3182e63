#!/usr/bin/python3
"""Speed of a run from Python against the CLI on the same scene (issue 6).

Both sides read the frames themselves (the CLI with stb in C++, Python with
PIL); the comparison that isolates the bindings is the pipeline time without
reading: CLI loop_s − Σ(load_ms + mask_ms) against Python's start/track calls
on preloaded frames. Usage: bench/python_vs_cli.py SCENE [REPEATS]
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
rows = []
for r in range(repeats):
    with tempfile.TemporaryDirectory() as d:
        out = json.loads(subprocess.run([cli, "track", "--quiet", "--no-report", "--swap-after", "30", "--scene", scene, "--out",
                                         os.path.join(d, "o")], check=True, capture_output=True).stdout)
        t = json.load(open(os.path.join(d, "o", "timings.json")))
        io_s = sum(f["load_ms"] + f["mask_ms"] for f in t["frames"]) / 1000
        cli_s = out["loop_s"] - io_s
    t0 = time.perf_counter()
    opts = hippo.PipelineOptions()
    opts.swap_after_frames = 30  # the same meshes at the same frames on both sides
    p = hippo.Pipeline(opts)
    for i in sorted(frames):
        m = masks[i] if masks[i] is not None and np.count_nonzero(masks[i]) >= 100 else None
        if not p.started:
            if m is not None:
                p.start(frames[i], m)
            continue
        p.track(frames[i], m)
    p.finish()
    py_s = time.perf_counter() - t0
    rows.append((cli_s, py_s))
    print("run %d: CLI pipeline %.3f s, Python pipeline %.3f s, ratio %.3f" % (r, cli_s, py_s, py_s / cli_s))
cli_m = np.median([a for a, _ in rows])
py_m = np.median([b for _, b in rows])
print("median: CLI %.3f s, Python %.3f s, Python/CLI %.3f (%d frames)" % (cli_m, py_m, py_m / cli_m, len(frames)))
