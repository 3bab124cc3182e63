#!/usr/bin/python3
"""Track one object through a BOP scene from Python and print ADD per frame.

The scene is read with plain Python (json, PIL, numpy); hippo gets numpy
frames, exactly what a live camera loop would hand it. Usage:

    PYTHONPATH=build/python /usr/bin/python3 examples/track_sequence.py SCENE_DIR [OBJ_ID]
"""
import argparse
import json
import os
import sys
import time

import numpy as np
from PIL import Image

import hippo


def load_scene(scene_dir):
    with open(os.path.join(scene_dir, "scene_camera.json")) as f:
        cameras = {int(k): v for k, v in json.load(f).items()}
    with open(os.path.join(scene_dir, "scene_gt.json")) as f:
        gt = {int(k): v for k, v in json.load(f).items()}
    return cameras, gt


def read_frame(scene_dir, im_id, cam):
    name = "%06d.png" % im_id
    color = np.asarray(Image.open(os.path.join(scene_dir, "rgb", name)).convert("RGB"), dtype=np.uint8)
    depth = np.asarray(Image.open(os.path.join(scene_dir, "depth", name)), dtype=np.uint16)
    K = np.asarray(cam["cam_K"], dtype=np.float64).reshape(3, 3)
    return hippo.make_frame(np.ascontiguousarray(color), np.ascontiguousarray(depth), K,
                            float(cam.get("depth_scale", 1.0)))


def read_mask(scene_dir, im_id, gt, obj_id):
    """The dataset's visible mask of obj_id (an all-zero mask when absent)."""
    for k, g in enumerate(gt.get(im_id, [])):
        if int(g["obj_id"]) == obj_id:
            path = os.path.join(scene_dir, "mask_visib", "%06d_%06d.png" % (im_id, k))
            return np.ascontiguousarray(np.asarray(Image.open(path).convert("L"), dtype=np.uint8))
    return None


def gt_pose(gt, im_id, obj_id):
    for g in gt.get(im_id, []):
        if int(g["obj_id"]) == obj_id:
            T = np.eye(4)
            T[:3, :3] = np.asarray(g["cam_R_m2c"], dtype=np.float64).reshape(3, 3)
            T[:3, 3] = np.asarray(g["cam_t_m2c"], dtype=np.float64) / 1000.0
            return T
    return None


def run(scene_dir, obj_id=1, options=None, min_mask_px=100):
    """The same loop as `hippo track --mask gt`: returns [(im_id, cam_from_obj, score, status)]."""
    cameras, gt = load_scene(scene_dir)
    p = hippo.Pipeline(options or hippo.PipelineOptions())
    out = []
    for im_id in sorted(cameras):
        frame = read_frame(scene_dir, im_id, cameras[im_id])
        mask = read_mask(scene_dir, im_id, gt, obj_id)
        seen = mask is not None and np.count_nonzero(mask) >= min_mask_px
        if not p.started:
            if seen:
                pose = p.start(frame, mask)
                if pose is not None:
                    out.append((im_id, pose, None, hippo.TrackStatus.tracking))
            continue
        r = p.track(frame, mask if seen else None)
        if r.status != hippo.TrackStatus.lost:
            out.append((im_id, r.cam_from_obj, r.score, r.status))
    p.finish()
    return out, p


def main():
    ap = argparse.ArgumentParser(description="Track one object through a BOP scene from Python and "
                                 "print ADD per frame (model-free; ADD against the scene's models/).")
    ap.add_argument("scene", help="BOP scene folder (scene_camera.json, rgb/, depth/, mask_visib/)")
    ap.add_argument("obj_id", nargs="?", type=int, default=1, help="object id (default 1)")
    args = ap.parse_args()
    scene_dir, obj_id = args.scene, args.obj_id
    if not os.path.isfile(os.path.join(scene_dir, "scene_camera.json")):
        ap.error("%s: not a BOP scene folder (no scene_camera.json)" % scene_dir)
    cameras, gt = load_scene(scene_dir)
    t0 = time.time()
    poses, p = run(scene_dir, obj_id)
    elapsed = time.time() - t0
    model_path = os.path.join(scene_dir, "models", "obj_%06d.ply" % obj_id)
    if not poses:
        print("no pose: the object was never seen or the dreamer failed:", p.last_dream.message)
        return 3
    model = hippo.read_mesh(model_path)["vertices"] if os.path.exists(model_path) else None
    # Model-free poses live in the dreamer's object frame: align them to the
    # GT model frame by the first frame (BundleSDF protocol, DESIGN.md §4).
    first_im, first_pose = poses[0][0], poses[0][1]
    align = np.linalg.inv(first_pose) @ gt_pose(gt, first_im, obj_id) if model is not None else None
    for im_id, pose, score, status in poses:
        line = "im %6d  status %-9s" % (im_id, status.name)
        if model is not None and gt_pose(gt, im_id, obj_id) is not None:
            add = hippo.add(model, pose @ align, gt_pose(gt, im_id, obj_id))
            line += "  ADD %.2f mm" % (1000 * add)
        print(line)
    print("%d frames in %.2f s (%.1f fps incl. reading), %d mesh updates" %
          (len(cameras), elapsed, len(cameras) / elapsed, len(p.versions) - 1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
