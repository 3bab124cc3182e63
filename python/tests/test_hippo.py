"""The Python module against the CLI (same scene, same results), bad arrays,
and the Python hooks (segmenter, in-process prior model)."""
import csv
import os
import subprocess
import sys

import numpy as np
import pytest

import hippo

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.environ.get("HIPPO_SOURCE_DIR", os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(SOURCE, "examples"))
import track_sequence  # noqa: E402

CLI = os.environ.get("HIPPO_CLI", os.path.join(SOURCE, "build", "hippo"))


@pytest.fixture(scope="module")
def scene(tmp_path_factory):
    d = tmp_path_factory.mktemp("py") / "scene"
    subprocess.run([CLI, "synth", "--trajectory", "orbit", "--frames", "40", "--noise", "--out", str(d)],
                   check=True, capture_output=True)
    return str(d)


def read_csv_poses(path):
    out = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            T = np.eye(4)
            T[:3, :3] = np.array([float(x) for x in row["R"].split()]).reshape(3, 3)
            T[:3, 3] = np.array([float(x) for x in row["t"].split()]) / 1000.0
            out[int(row["im_id"])] = T
    return out


def test_python_equals_cli(scene, tmp_path):
    out = tmp_path / "cli"
    # Reproducible swaps (an update swaps in 10 frames after it started) so
    # that both runs see the same meshes at the same frames.
    subprocess.run([CLI, "track", "--quiet", "--swap-after", "10", "--scene", scene, "--out", str(out)],
                   check=True, capture_output=True)
    cli = read_csv_poses(out / "poses.csv")
    opts = hippo.PipelineOptions()
    opts.swap_after_frames = 10
    py, p = track_sequence.run(scene, 1, opts)
    assert len(py) == len(cli) == 40
    for im_id, pose, _, _ in py:
        assert np.max(np.abs(pose - cli[im_id])) < 1e-9, im_id
    assert len(p.versions) > 1  # meshes were updated on the way
    m = p.mesh()
    assert m["vertices"].shape[1] == 3 and m["faces"].dtype == np.int32
    assert m["colors"].shape == m["vertices"].shape
    # The builtin hull reports the share of contradicting images of each back it tried.
    tried = p.last_dream.back_contradicted
    assert "half_turn" in tried and all(0 <= v <= 1 for v in tried.values()), tried


def frame_arrays(h=48, w=64):
    return (np.zeros((h, w, 3), np.uint8), np.ones((h, w), np.float32),
            np.array([[50.0, 0, w / 2], [0, 50.0, h / 2], [0, 0, 1]]))


@pytest.mark.parametrize("bad, arg", [
    (lambda c, d, K: (c.astype(np.float32), d, K), "color"),
    (lambda c, d, K: (c[:, :, :2].copy(), d, K), "color"),
    (lambda c, d, K: (c[:, ::2].copy(), d, K), "depth"),
    (lambda c, d, K: (c, d.astype(np.float64), K), "depth"),
    (lambda c, d, K: (c, np.asfortranarray(d), K), "depth"),
    (lambda c, d, K: (c, d, K[:2]), "K"),
    (lambda c, d, K: (c, d * np.nan, K), "depth"),
])
def test_bad_frames_raise_value_error_naming_the_argument(bad, arg):
    c, d, K = bad(*frame_arrays())
    with pytest.raises(ValueError, match=arg):
        hippo.make_frame(c, d, K)


def test_uint16_depth_needs_a_scale():
    c, d, K = frame_arrays()
    with pytest.raises(ValueError, match="depth_scale"):
        hippo.make_frame(c, (d * 1000).astype(np.uint16), K, 0.0)
    f = hippo.make_frame(c, (d * 1000).astype(np.uint16), K, 1.0)
    assert np.allclose(f.depth, 1.0)


def test_bad_mask_pose_and_mesh(scene):
    cameras, gt = track_sequence.load_scene(scene)
    frame = track_sequence.read_frame(scene, 0, cameras[0])
    p = hippo.Pipeline()
    with pytest.raises(ValueError, match="mask"):
        p.start(frame, np.zeros((3, 3), np.uint8))
    with pytest.raises(ValueError, match="start"):
        p.track(frame)
    model = hippo.read_mesh(os.path.join(scene, "models", "obj_000001.ply"))
    pose = track_sequence.gt_pose(gt, 0, 1)
    not_rotation = pose.copy()
    not_rotation[:3, :3] *= 2
    with pytest.raises(ValueError, match="cam_from_obj"):
        hippo.refine(model["vertices"], model["faces"], model["colors"], frame, not_rotation)
    with pytest.raises(ValueError, match="faces"):
        hippo.refine(model["vertices"], model["faces"] + 10**6, None, frame, pose)
    # A good call: refining from the GT pose stays there.
    r = hippo.refine(model["vertices"], model["faces"], model["colors"], frame, pose,
                     track_sequence.read_mask(scene, 0, gt, 1))
    assert r.has_pose and np.linalg.norm(r.cam_from_obj[:3, 3] - pose[:3, 3]) < 0.005


def test_refiner_built_once_gives_the_functions_results(scene):
    cameras, gt = track_sequence.load_scene(scene)
    frame = track_sequence.read_frame(scene, 0, cameras[0])
    mask = track_sequence.read_mask(scene, 0, gt, 1)
    model = hippo.read_mesh(os.path.join(scene, "models", "obj_000001.ply"))
    pose = track_sequence.gt_pose(gt, 0, 1)
    refiner = hippo.Refiner(model["vertices"], model["faces"], model["colors"])
    a = refiner.refine(frame, pose, mask)
    b = hippo.refine(model["vertices"], model["faces"], model["colors"], frame, pose, mask)
    assert a.has_pose and np.array_equal(a.cam_from_obj, b.cam_from_obj)
    g = refiner.register(frame, mask)
    h = hippo.register(model["vertices"], model["faces"], model["colors"], frame, mask)
    assert g.ok and np.array_equal(g.cam_from_obj, h.cam_from_obj)
    points = np.ascontiguousarray(model["vertices"][::10])
    assert hippo.adds(points, g.cam_from_obj, pose) < 0.01  # registered from scratch
    with pytest.raises(ValueError, match="faces"):
        hippo.Refiner(model["vertices"], np.zeros((0, 3), np.int32))


def test_segmenter_and_prior_model_hooks(scene):
    cameras, gt = track_sequence.load_scene(scene)
    frame = track_sequence.read_frame(scene, 0, cameras[0])
    mask = track_sequence.read_mask(scene, 0, gt, 1)
    calls = {"seg": 0, "prior": 0}

    def segmenter(color, depth):
        assert color.shape == (frame.camera.height, frame.camera.width, 3) and depth.dtype == np.float32
        calls["seg"] += 1
        return mask

    # An in-process "image-to-3D model": the measured points of the view at
    # an arbitrary scale (3x), completed by their mirror image behind them.
    def prior_model(color, depth, m, K):
        calls["prior"] += 1
        v, u = np.nonzero((m > 0) & (depth > 0))
        z = depth[v, u].astype(np.float64)
        pts = np.stack([(u - K[0, 2]) * z / K[0, 0], (v - K[1, 2]) * z / K[1, 1], z], axis=1)
        c = pts.mean(axis=0)
        back = pts.copy()
        back[:, 2] = 2 * c[2] - back[:, 2] + 0.02
        full = np.ascontiguousarray(np.vstack([pts, back]) * 3.0)
        return full, None, np.ascontiguousarray(pts * 3.0)

    p = hippo.Pipeline()
    p.set_segmenter(segmenter)
    p.set_prior_model(prior_model)
    pose = p.start(frame)
    assert pose is not None, p.last_dream.message
    assert calls == {"seg": 1, "prior": 1}
    assert abs(p.last_dream.scale - 3.0) < 0.06  # s = g_max / r_max (Eq. 1)
    r = p.track(track_sequence.read_frame(scene, 1, cameras[1]))
    assert r.status != hippo.TrackStatus.lost and calls["seg"] == 2
    # Colour fusion ran on the tracked frame (or it was not its turn: -1).
    assert r.fuse_ms >= 0 and -1 <= r.new_surface_share <= 1 and isinstance(r.surface_keyframe, bool)
    assert hippo.PipelineOptions().fusion.enabled

    def failing(color, depth, m, K):
        raise RuntimeError("model weights not found")

    q = hippo.Pipeline()
    q.set_prior_model(failing)
    assert q.start(frame, mask) is None
    assert q.last_dream.status == hippo.DreamStatus.prior_failed
    assert "weights" in q.last_dream.message


def test_metrics():
    pts = np.random.default_rng(0).normal(size=(500, 3)) * 0.05
    T = np.eye(4)
    S = np.eye(4)
    S[:3, 3] = [0.05, 0, 0]
    assert hippo.add(pts, T, T) == 0.0
    assert abs(hippo.add(pts, S, T) - 0.05) < 1e-12
    assert hippo.adds(pts, S, T) <= hippo.add(pts, S, T)
    assert hippo.voc_auc([0.0] * 10, 10) == pytest.approx(100.0)


def test_every_hull_option_reaches_the_dreamer():
    import json
    o = hippo.DreamerOptions()
    o.prior.hull.occlusion_aware = True
    o.prior.hull.back = hippo.HullBack.columns
    j = json.loads(o.to_json())
    assert j["prior"]["hull"]["occlusion_aware"] is True
    assert j["prior"]["hull"]["back"] == "columns"
    p = o.patched('{"prior": {"hull": {"mirror_tol_m": 0.004}}}')
    assert p.prior.hull.mirror_tol_m == 0.004 and p.prior.hull.occlusion_aware
    with pytest.raises(ValueError, match="unknown option 'prior.hul'"):
        o.patched('{"prior": {"hul": {}}}')


def test_spin_check_options_reach_the_pipeline():
    import json
    o = hippo.PipelineOptions()
    assert o.tracker.spin.gap_frames == 2 and max(abs(a) for a in o.tracker.spin.angles_deg) == 90
    o.tracker.spin.drop = 0.1
    o.tracker.spin.angles_deg = [-20.0, 20.0]
    o.tracker.spin.screen_keep = 0
    o.tracker.spin.axis_share = 0.0
    j = json.loads(o.to_json())["tracker"]["spin_check"]
    assert j["drop"] == 0.1 and j["angles_deg"] == [-20.0, 20.0] and j["screen_keep"] == 0
    assert j["axis_share"] == 0.0
    bad = hippo.SpinCheckOptions()
    bad.angles_deg = [0.0]
    with pytest.raises(ValueError, match="angles_deg"):
        bad.check()
    bad = hippo.SpinCheckOptions()
    bad.screen_crop_px = 4
    with pytest.raises(ValueError, match="screen_crop_px"):
        bad.check()


def test_crop_depth_band_and_fine_colour_weight_reach_the_pipeline():
    import json
    o = hippo.PipelineOptions()
    assert o.tracker.refine.crop.depth_band_m == 0.01 and o.tracker.refine.color_fine_weight == 1.0
    o.tracker.refine.crop.depth_band_m = 0.0  # the nearest pixel, as before
    o.tracker.refine.color_fine_weight = 0.5
    j = json.loads(o.to_json())["tracker"]
    assert j["depth_band_m"] == 0.0 and j["color_fine_weight"] == 0.5
    bad = hippo.PipelineOptions()
    bad.tracker.refine.crop.depth_band_m = -1.0
    with pytest.raises(ValueError, match="depth_band_m"):
        bad.check()


def test_scene_layouts_and_live_example(scene, tmp_path):
    """hippo.Scene reads a converted FoundationPose folder like the BOP one; the live-camera
    example streams a pose line per frame from it; the examples answer --help."""
    fp = tmp_path / "fp"
    subprocess.run([CLI, "convert", "--scene", scene, "--to", "foundationpose", "--out", str(fp)],
                   check=True, capture_output=True)
    a, b = hippo.Scene(scene), hippo.Scene(str(fp))
    assert (a.layout, b.layout) == ("bop", "foundationpose")
    assert a.image_ids() == b.image_ids() == list(range(40))
    fa, fb = a.load_frame(7), b.load_frame(7)
    assert np.array_equal(fa.color, fb.color)
    assert np.max(np.abs(fa.depth - fb.depth)) < 0.00051  # BOP 0.1 mm -> FP 1 mm (rounded)
    assert np.array_equal(a.object_mask(7, 1), b.object_mask(7, 1))
    assert np.allclose(a.gt_pose(7, 1), b.gt_pose(7, 1))
    assert hippo.segment_tabletop(fa) is not None
    env = dict(os.environ, PYTHONPATH=os.path.dirname(hippo.__file__))
    r = subprocess.run(["/usr/bin/python3", os.path.join(SOURCE, "examples", "live_camera.py"), "--scene",
                        str(fp), "--frames", "12", "--fps", "0"], check=True, capture_output=True, text=True,
                       env=env)
    import json
    lines = [json.loads(x) for x in r.stdout.splitlines()]
    assert [x["frame"] for x in lines] == ["%06d" % i for i in range(12)]
    assert lines[0]["status"] == "started" and all(x["status"] == "tracking" for x in lines[1:]), r.stdout
    gt = a.gt_pose(11, 1)
    # Model-free poses are in the dreamer's frame: compare the object's centre motion instead.
    assert np.linalg.norm(np.asarray(lines[11]["cam_from_obj"])[:3, 3] - gt[:3, 3]) < 0.05
    assert len(lines[5]["box_corners"]) == 8
    for ex in ("live_camera.py", "track_sequence.py"):
        h = subprocess.run(["/usr/bin/python3", os.path.join(SOURCE, "examples", ex), "--help"],
                           capture_output=True, text=True, env=env)
        assert h.returncode == 0 and "usage:" in h.stdout, (ex, h.stderr)
