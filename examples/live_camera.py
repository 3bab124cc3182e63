#!/usr/bin/python3
"""A live camera loop: frames in one by one, a pose out per frame (what a robot runs).

With pyrealsense2 installed and no --scene, frames come from the first RealSense camera
(colour and depth aligned to colour); the object is the one on the table under --prompt
(the tabletop segmenter, first frame only). Otherwise frames are fed one by one from a
scene folder of any layout hippo reads (BOP, FoundationPose, TUM), paced like a camera with
--fps. Either way the start frame's mask is the only mask hippo gets; later frames are
tracked against hippo's own render (`hippo track --mask first`).

Each frame prints one JSON line: frame, status, score, cam_from_obj (4x4, metres) and the
object's box in the camera frame (8 corners, metres) for a grasp planner.

    PYTHONPATH=build/python /usr/bin/python3 examples/live_camera.py --scene demo_out/scene
"""
import argparse
import json
import sys
import time

import numpy as np

import hippo


def realsense_frames(width, height, fps):
    """(color HxWx3 uint8, depth HxW uint16 mm, K) from a RealSense, depth aligned to colour."""
    import pyrealsense2 as rs
    pipe, cfg = rs.pipeline(), rs.config()
    cfg.enable_stream(rs.stream.color, width, height, rs.format.rgb8, fps)
    cfg.enable_stream(rs.stream.depth, width, height, rs.format.z16, fps)
    profile = pipe.start(cfg)
    scale_mm = profile.get_device().first_depth_sensor().get_depth_scale() * 1000.0
    align = rs.align(rs.stream.color)
    try:
        while True:
            fs = align.process(pipe.wait_for_frames())
            c, d = fs.get_color_frame(), fs.get_depth_frame()
            i = c.profile.as_video_stream_profile().intrinsics
            K = np.array([[i.fx, 0, i.ppx], [0, i.fy, i.ppy], [0, 0, 1]], np.float64)
            yield (hippo.make_frame(np.asanyarray(c.get_data()).copy(), np.asanyarray(d.get_data()).copy(),
                                    K, scale_mm), None, str(c.get_frame_number()))
    finally:
        pipe.stop()


def scene_frames(scene, obj_id, fps, camera):
    """Frames of a scene folder, paced like a camera at `fps` (0: as fast as tracking)."""
    o = hippo.SceneOptions()
    if camera:
        o.camera_file = camera
    s = hippo.Scene(scene, o)
    t0 = time.monotonic()
    for n, im in enumerate(s.image_ids()):
        if fps > 0:
            time.sleep(max(0.0, t0 + n / fps - time.monotonic()))
        yield s.load_frame(im), s.object_mask(im, obj_id), s.frame_name(im)


def box_in_object(vertices):
    """The 8 corners of the mesh's box in its own frame."""
    lo, hi = vertices.min(axis=0), vertices.max(axis=0)
    return np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scene", help="feed frames from this folder (any layout) instead of a RealSense")
    ap.add_argument("--camera", help="intrinsics JSON for a TUM folder (see `hippo track --help`)")
    ap.add_argument("--obj-id", type=int, default=1, help="object id of the scene's masks")
    ap.add_argument("--fps", type=float, default=30.0, help="--scene: pace frames like a camera (0: no pacing)")
    ap.add_argument("--frames", type=int, default=0, help="stop after this many frames (0: all / forever)")
    ap.add_argument("--prompt", help="u,v: a pixel on the object in the first frame (tabletop segmenter)")
    ap.add_argument("--size", default="640x480", help="RealSense stream size")
    args = ap.parse_args()
    prompt = tuple(int(v) for v in args.prompt.split(",")) if args.prompt else None
    if args.scene:
        frames = scene_frames(args.scene, args.obj_id, args.fps, args.camera)
    else:
        try:
            import pyrealsense2  # noqa: F401
        except ImportError:
            ap.error("pyrealsense2 is not installed: pass --scene DIR to feed frames from a folder")
        w, h = (int(v) for v in args.size.split("x"))
        frames = realsense_frames(w, h, 30)

    p = hippo.Pipeline(hippo.PipelineOptions())
    box, box_version = None, -1  # recomputed when a mesh update is swapped in
    for n, (frame, mask, name) in enumerate(frames):
        if args.frames and n >= args.frames:
            break
        t = time.monotonic()
        line = {"frame": name}
        if not p.started:
            if mask is None:  # a camera, or a layout without masks: the segmenter finds the object
                mask = hippo.segment_tabletop(frame, prompt)
            pose = p.start(frame, mask) if mask is not None and np.count_nonzero(mask) >= 100 else None
            if pose is None:
                line["status"] = "not_started"
                print(json.dumps(line), flush=True)
                continue
            line.update(status="started", score=None, cam_from_obj=pose)
        else:
            r = p.track(frame)  # no mask: tracked against hippo's own render
            line.update(status=r.status.name, score=r.score, cam_from_obj=r.cam_from_obj)
        T = np.asarray(line["cam_from_obj"])
        line["cam_from_obj"] = T.round(6).tolist()
        if len(p.versions) != box_version:
            box, box_version = box_in_object(p.mesh()["vertices"]), len(p.versions)
        line["box_corners"] = (box @ T[:3, :3].T + T[:3, 3]).round(5).tolist()
        line["ms"] = round((time.monotonic() - t) * 1000, 2)
        print(json.dumps(line), flush=True)
    p.finish()
    return 0


if __name__ == "__main__":
    sys.exit(main())
