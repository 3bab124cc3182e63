#!/usr/bin/python3
"""Latency of `hippo track --follow --stream-poses` behind a camera driver (issue 21).

A writer thread copies the frames of a FoundationPose-layout folder into a live folder at a
camera's rate (rgb, then depth, each written in place: a real driver's non-atomic writes); the
time a frame's last file is closed is its "complete" time. hippo follows the folder and prints a
pose line per frame; the reader stamps each line as it arrives. Latency = arrival - complete.
Prints one JSON object: frames written / with a line / skipped, latency median, p95, max [ms].

Usage: follow_latency.py HIPPO FP_SCENE LIVE_DIR [--fps 30] [--load N]
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import threading
import time


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("hippo")
    ap.add_argument("scene", help="FoundationPose-layout folder (e.g. from `hippo convert`)")
    ap.add_argument("live", help="live folder to create (removed first)")
    ap.add_argument("--fps", type=float, default=30.0)
    ap.add_argument("--load", type=int, default=0, help="busy processes running beside (CPU load)")
    ap.add_argument("--latest", action="store_true", help="hippo --latest: skip frames that queued up")
    a = ap.parse_args()
    names = sorted(os.listdir(os.path.join(a.scene, "rgb")))
    shutil.rmtree(a.live, ignore_errors=True)
    for sub in ("rgb", "depth", "masks"):
        os.makedirs(os.path.join(a.live, sub))
    shutil.copy(os.path.join(a.scene, "cam_K.txt"), a.live)
    complete = {}

    def write(n, name):
        shutil.copyfile(os.path.join(a.scene, "rgb", name), os.path.join(a.live, "rgb", name))
        if n == 0:
            shutil.copyfile(os.path.join(a.scene, "masks", name), os.path.join(a.live, "masks", name))
        shutil.copyfile(os.path.join(a.scene, "depth", name), os.path.join(a.live, "depth", name))
        complete[os.path.splitext(name)[0]] = time.monotonic()

    write(0, names[0])
    busy = [subprocess.Popen(["/bin/sh", "-c", "while :; do :; done"]) for _ in range(a.load)]
    out = os.path.join(os.path.dirname(os.path.abspath(a.live)), "follow_out")
    shutil.rmtree(out, ignore_errors=True)
    proc = subprocess.Popen([a.hippo, "track", "--scene", a.live, "--follow", "--idle-timeout", "2",
                             "--stream-poses", "--no-report", "--out", out] + (["--latest"] if a.latest else []),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, bufsize=1)
    arrived = {}
    statuses = {}

    def writer():
        time.sleep(1.0)  # the first frame dreams (~0.3 s); a camera would not wait
        t0 = time.monotonic()
        for n, name in enumerate(names[1:], start=1):
            time.sleep(max(0.0, t0 + n / a.fps - time.monotonic()))
            write(n, name)

    w = threading.Thread(target=writer)
    w.start()
    for line in proc.stdout:
        t = time.monotonic()
        j = json.loads(line)
        arrived[j["frame"]] = t
        statuses[j["frame"]] = j["status"]
    w.join()
    err = proc.stderr.read()
    proc.wait()
    for b in busy:
        b.kill()
    lat = sorted((arrived[k] - complete[k]) * 1e3 for k in arrived
                 if k in complete and k != os.path.splitext(names[0])[0] and statuses[k] != "skipped_stale")
    pct = lambda q: lat[min(len(lat) - 1, int(q * (len(lat) - 1) + 0.5))] if lat else float("nan")
    print(json.dumps({
        "fps": a.fps, "load": a.load, "latest": a.latest, "frames_written": len(names), "lines": len(arrived),
        "skipped": len(names) - len(arrived),
        "with_pose": sum(1 for s in statuses.values() if s in ("tracking", "uncertain")),
        "skipped_stale": sum(1 for s in statuses.values() if s == "skipped_stale"),
        "statuses": sorted(set(statuses.values())),
        "latency_ms": {"median": round(pct(0.5), 2), "p95": round(pct(0.95), 2), "max": round(lat[-1], 2) if lat else None},
        "exit": proc.returncode,
    }))
    if proc.returncode not in (0, 4):
        sys.stderr.write(err)
        sys.exit(1)


if __name__ == "__main__":
    main()
