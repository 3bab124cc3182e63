#!/usr/bin/env python3
"""Tables and pictures of bench/dreamer_sweep.sh (issue 19's dreamer viewpoint sweep).

usage: dreamer_sweep.py OUT [--az-step N] [--worst 5]

Reads OUT/views/SCENE.meta ("set name id pose") and OUT/views/SCENE/K.{json,rc} (the answers
of `hippo dream --eval`), OUT/runs/SCENE/K/{mesh.ply,pose.csv} and OUT/scenes/SCENE (the BOP
scene synth wrote). Writes OUT/views.csv, OUT/tables.md and OUT/worst/NN_SCENE_K.png.

Per view: CD x10^3 and F-score at 5 mm (the mesh brought into the GT model frame with the
dream's and the frame's GT pose), the extent error |est - gt| / gt along each of the model's
own axes, and the depth ratio: the dreamed mesh's extent along the input camera's line of
sight over the GT model's (both in the camera frame, each with its own pose). A view whose
dream made no mesh (exit 3) counts as CD = inf, F = 0, extents not within 15 %.
Halves: even object id (YCB number, BOP obj id) = tuning, odd = held-out (as generalisation.sh).
Views are selected by azimuth index % az_step == 0 (12 azimuths, 3 elevations per scene).
"""
import argparse
import json
import math
import os
import sys

import numpy as np

AZIMUTHS, ELEVATIONS = 12, [15, 35, 60]
EXT_TOL = 0.15


def read_ply(path):
    """Vertices (N,3) and faces (M,3) of a binary little-endian or ASCII PLY."""
    with open(path, "rb") as f:
        fmt, elems, cur = "", [], None
        while True:
            line = f.readline().decode("ascii", "replace").strip()
            if line.startswith("format"):
                fmt = line.split()[1]
            elif line.startswith("element"):
                _, name, n = line.split()
                cur = {"name": name, "n": int(n), "props": []}
                elems.append(cur)
            elif line.startswith("property"):
                w = line.split()
                cur["props"].append(("list", w[2], w[3], w[4]) if w[1] == "list" else (w[1], w[2]))
            elif line == "end_header":
                break
        tm = {"float": "f4", "float32": "f4", "double": "f8", "float64": "f8", "uchar": "u1", "uint8": "u1",
              "char": "i1", "int8": "i1", "short": "i2", "int16": "i2", "ushort": "u2", "uint16": "u2",
              "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4"}
        V = F = None
        if fmt == "ascii":
            rest = f.read().decode().split()
            pos = 0
            for e in elems:
                if e["name"] == "vertex":
                    np_ = len(e["props"])
                    a = np.array(rest[pos:pos + e["n"] * np_], float).reshape(e["n"], np_)
                    names = [p[1] for p in e["props"]]
                    V = a[:, [names.index("x"), names.index("y"), names.index("z")]]
                    pos += e["n"] * np_
                elif e["name"] == "face":
                    F = []
                    for _ in range(e["n"]):
                        c = int(rest[pos]); F.append([int(x) for x in rest[pos + 1:pos + 1 + c]][:3]); pos += 1 + c
                    F = np.array(F, int)
            return V, F
        for e in elems:
            if e["name"] == "vertex":
                dt = np.dtype([(p[1], "<" + tm[p[0]]) for p in e["props"]])
                a = np.frombuffer(f.read(e["n"] * dt.itemsize), dtype=dt)
                V = np.stack([a["x"], a["y"], a["z"]], 1).astype(float)
            elif e["name"] == "face":
                p = e["props"][0]
                ct, it = "<" + tm[p[1]], "<" + tm[p[2]]
                if len(e["props"]) == 1:
                    # Fast path: all triangles.
                    dt = np.dtype([("c", ct), ("i", it, (3,))])
                    a = np.frombuffer(f.read(e["n"] * dt.itemsize), dtype=dt)
                    if (a["c"] == 3).all():
                        F = a["i"].astype(int)
                        continue
                raise ValueError(f"{path}: only triangle faces without extra properties")
            else:
                raise ValueError(f"{path}: unexpected element {e['name']}")
        return V, F


def read_pose_csv(path):
    row = open(path).read().splitlines()[1].split(",")
    R = np.array(row[4].split(), float).reshape(3, 3)
    t = np.array(row[5].split(), float)
    return R, t


def scene_gt(scene, k):
    g = json.load(open(os.path.join(scene, "scene_gt.json")))[str(k)][0]
    return np.array(g["cam_R_m2c"], float).reshape(3, 3), np.array(g["cam_t_m2c"], float)


def scene_K(scene, k):
    return np.array(json.load(open(os.path.join(scene, "scene_camera.json")))[str(k)]["cam_K"], float).reshape(3, 3)


def q(v, p):
    v = np.sort(np.asarray(v, float))
    if len(v) == 0:
        return float("nan")
    return float(v[min(len(v) - 1, int(p * (len(v) - 1) + 0.5))])  # nearest rank, as tests/synth


def collect(out, az_step):
    rows, missing = [], 0
    vdir = os.path.join(out, "views")
    gt_cache = {}
    for meta in sorted(x for x in os.listdir(vdir) if x.endswith(".meta")):
        s = meta[:-5]
        set_, name, oid, pose = open(os.path.join(vdir, meta)).read().split()
        scene = os.path.join(out, "scenes", s)
        for e in range(len(ELEVATIONS)):
            for a in range(0, AZIMUTHS, az_step):
                k = e * AZIMUTHS + a
                base = os.path.join(vdir, s, str(k))
                if not os.path.exists(base + ".rc"):
                    missing += 1
                    continue
                r = {"scene": s, "set": set_, "name": name, "id": int(oid), "pose": pose, "k": k,
                     "elev": ELEVATIONS[e], "azim": 30 * a, "half": "even" if int(oid) % 2 == 0 else "odd",
                     "rc": int(open(base + ".rc").read().strip() or -1)}
                try:
                    j = json.load(open(base + ".json"))
                except Exception:
                    j = {}
                r["status"] = j.get("status", "no answer")
                r["hull_back"] = j.get("hull_back", "")
                r["footprint"] = j.get("footprint", "")
                r["axis_push_mm"] = j.get("axis_push_mm", float("nan"))
                r["dream_ms"] = j.get("timings_ms", {}).get("total", float("nan"))
                ev = j.get("eval")
                if r["rc"] == 0 and ev:
                    r["cd"] = ev["chamfer_x1e3"]
                    r["f"] = ev["fscore_5mm"]
                    r["ext_err"] = ev["extent_rel_err_model_axes"]
                    r["ext_mm"] = ev["extent_model_axes_mm"]
                    r["gt_ext_mm"] = ev["gt_extent_model_axes_mm"]
                    # Line-of-sight thickness: extents in the camera frame, each mesh with its own pose.
                    try:
                        V, _ = read_ply(os.path.join(out, "runs", s, str(k), "mesh.ply"))
                        R, t = read_pose_csv(os.path.join(out, "runs", s, str(k), "pose.csv"))
                        if s not in gt_cache:
                            gt_cache[s] = read_ply(os.path.join(scene, "models", "obj_000001.ply"))[0]
                        Rg, tg = scene_gt(scene, k)
                        P = V @ R.T + t
                        G = gt_cache[s] @ Rg.T + tg
                        de, ge = P.max(0) - P.min(0), G.max(0) - G.min(0)
                        r["depth_ratio"] = de[2] / ge[2]
                        r["width_ratio"] = de[0] / ge[0]
                        r["height_ratio"] = de[1] / ge[1]
                    except Exception as ex:  # a missing mesh file: leave the ratios out
                        print(f"{s}/{k}: {ex}", file=sys.stderr)
                else:
                    r["cd"], r["f"], r["ext_err"] = float("inf"), 0.0, [float("inf")] * 3
                r["ext_worst"] = max(r["ext_err"])
                r["ext_ok"] = r["ext_worst"] <= EXT_TOL
                rows.append(r)
    return rows, missing


def label(r):
    return {"ycb": "YCB ", "ycbv": "YCB-V ", "lm": "LM "}[r["set"]] + r["name"]


def stats(rs):
    cd = [r["cd"] for r in rs]
    return {"n": len(rs), "cd_med": q(cd, 0.5), "cd_p90": q(cd, 0.9), "cd_max": max(cd) if cd else float("nan"),
            "f_med": q([r["f"] for r in rs], 0.5), "ext_ok": np.mean([r["ext_ok"] for r in rs]) if rs else float("nan"),
            "ext_med": q([r["ext_worst"] for r in rs], 0.5), "fails": sum(r["rc"] != 0 for r in rs),
            "depth_med": q([r["depth_ratio"] for r in rs if "depth_ratio" in r], 0.5)}


def fmt(x, d=2):
    if isinstance(x, float) and math.isinf(x):
        return "fail"
    if isinstance(x, float) and math.isnan(x):
        return "—"
    return f"{x:.{d}f}"


def stat_cells(st):
    return (f"{st['n']} | {fmt(st['cd_med'])} | {fmt(st['cd_p90'])} | {fmt(st['cd_max'], 1)} | {fmt(st['f_med'])} | "
            f"{fmt(100 * st['ext_ok'], 0)} % | {fmt(100 * st['ext_med'], 1)} % | {fmt(st['depth_med'])} | {st['fails']}")


STAT_HEAD = ("views | CD med | CD p90 | CD worst | F@5mm med | extents ≤15 % | worst-axis ext err med | "
             "depth ratio med | no mesh")


def tables(rows, missing, out, az_step, worst_list):
    L = []
    L.append(f"# Dreamer viewpoint sweep (bench/dreamer_sweep.sh)\n")
    L.append(f"{len(rows)} views ({missing} not run yet), azimuth every {30 * az_step}°, elevations "
             f"{', '.join(map(str, ELEVATIONS))}°, poses upright and side, D435-like noise, gt masks. "
             f"CD ×10³; F-score at 5 mm; 'extents ≤15 %' = share of views whose three extents along the model's own "
             f"axes are all within 15 %; 'depth ratio' = the dream's extent along the input line of sight / the GT "
             f"model's; halves by id parity: even = tuning, odd = held-out.\n")
    L.append("## Per half and overall\n")
    L.append("| half | " + STAT_HEAD + " | targets (CD med ≤ 3, p90 ≤ 8, extents ≥ 90 %) |")
    L.append("|---|" + "---:|" * 9 + "---|")
    for h, hl in [("even", "even (tuning)"), ("odd", "odd (held-out)"), (None, "overall")]:
        rs = [r for r in rows if h is None or r["half"] == h]
        if not rs:
            continue
        st = stats(rs)
        ok = [st["cd_med"] <= 3, st["cd_p90"] <= 8, st["ext_ok"] >= 0.9]
        L.append(f"| {hl} | {stat_cells(st)} | {' '.join('yes' if x else 'no' for x in ok)} |")
    L.append("\n## Per half, pose and elevation\n")
    L.append("| half | pose | elev | " + STAT_HEAD + " |")
    L.append("|---|---|---|" + "---:|" * 9)
    for h in ["even", "odd"]:
        for p in ["upright", "side"]:
            for e in [None] + ELEVATIONS:
                rs = [r for r in rows if r["half"] == h and r["pose"] == p and (e is None or r["elev"] == e)]
                if rs:
                    L.append(f"| {h} | {p} | {'all' if e is None else str(e) + '°'} | {stat_cells(stats(rs))} |")
    L.append("\n## Per object (both poses)\n")
    L.append("| object | id | half | " + STAT_HEAD + " | CD med upright / side | extents ≤15 % upright / side |")
    L.append("|---|---:|---|" + "---:|" * 9 + "---|---|")
    objs = sorted({(r["half"], r["set"], r["name"]) for r in rows}, key=lambda x: (x[0], x[1], x[2]))
    for h, set_, name in objs:
        rs = [r for r in rows if r["set"] == set_ and r["name"] == name]
        up = [r for r in rs if r["pose"] == "upright"]
        sd = [r for r in rs if r["pose"] == "side"]
        su, ss = stats(up) if up else None, stats(sd) if sd else None
        L.append(f"| {label(rs[0])} | {rs[0]['id']} | {h} | {stat_cells(stats(rs))} | "
                 f"{fmt(su['cd_med']) if su else '—'} / {fmt(ss['cd_med']) if ss else '—'} | "
                 f"{fmt(100 * su['ext_ok'], 0) if su else '—'} / {fmt(100 * ss['ext_ok'], 0) if ss else '—'} % |")
    L.append("\n## Which back the hull built\n")
    L.append("| hull back | half | views | CD med | CD p90 | extents ≤15 % | depth ratio med |")
    L.append("|---|---|---:|---:|---:|---:|---:|")
    for b in sorted({r["hull_back"] for r in rows}):
        for h in ["even", "odd"]:
            rs = [r for r in rows if r["hull_back"] == b and r["half"] == h]
            if rs:
                st = stats(rs)
                L.append(f"| {b or '(none)'} | {h} | {st['n']} | {fmt(st['cd_med'])} | {fmt(st['cd_p90'])} | "
                         f"{fmt(100 * st['ext_ok'], 0)} % | {fmt(st['depth_med'])} |")
    # Failure modes: of the views with an extent beyond 15 %, along which camera direction.
    bad = [r for r in rows if not r["ext_ok"] and "depth_ratio" in r]
    if bad:
        L.append("\n## Views with an extent off by more than 15 %: along which camera direction\n")
        L.append("Ratios dream / GT of the extents in the input camera frame (x right, y down, z the line of sight); "
                 "'thick' / 'thin' = depth ratio > 1.15 / < 0.85.\n")
        L.append("| half | views off | depth ratio med | thick along sight | thin along sight | width ratio med | height ratio med |")
        L.append("|---|---:|---:|---:|---:|---:|---:|")
        for h in ["even", "odd"]:
            rs = [r for r in bad if r["half"] == h]
            if rs:
                d = [r["depth_ratio"] for r in rs]
                L.append(f"| {h} | {len(rs)} | {fmt(q(d, 0.5))} | {sum(x > 1.15 for x in d)} | {sum(x < 0.85 for x in d)} | "
                         f"{fmt(q([r['width_ratio'] for r in rs], 0.5))} | {fmt(q([r['height_ratio'] for r in rs], 0.5))} |")
    L.append("\n## The 15 worst views by CD\n")
    L.append("| object | pose | elev | azim | CD | F@5mm | ext err x / y / z (model axes) | depth ratio | hull back | footprint | axis push mm |")
    L.append("|---|---|---:|---:|---:|---:|---|---:|---|---|---:|")
    for r in sorted(rows, key=lambda r: -r["cd"])[:15]:
        L.append(f"| {label(r)} | {r['pose']} | {r['elev']} | {r['azim']} | {fmt(r['cd'], 1)} | {fmt(r['f'])} | "
                 f"{' / '.join(fmt(100 * e, 0) for e in r['ext_err'])} % | {fmt(r.get('depth_ratio', float('nan')))} | "
                 f"{r['hull_back']} | {r['footprint']} | {fmt(r['axis_push_mm'], 1)} |")
    if worst_list:
        L.append("\n## Pictures of the five worst views (the worst view of each of the five worst objects)\n")
        for i, (r, png) in enumerate(worst_list):
            L.append(f"{i + 1}. {label(r)}, {r['pose']}, elevation {r['elev']}°, azimuth {r['azim']}°: CD {fmt(r['cd'], 1)}, "
                     f"F {fmt(r['f'])}, ext err {' / '.join(fmt(100 * e, 0) for e in r['ext_err'])} %, "
                     f"hull back {r['hull_back']} — `{png}`")
    ms = [r["dream_ms"] for r in rows if not math.isnan(r["dream_ms"])]
    L.append(f"\nDream time (timings_ms.total, without --eval): median {fmt(q(ms, 0.5), 0)} ms, p90 {fmt(q(ms, 0.9), 0)} ms.")
    bf = os.path.join(out, "logs", "dream_batches.txt")
    if os.path.exists(bf):
        for line in open(bf):
            n, t0, t1, jobs = line.split()
            if int(n) > 0:
                L.append(f"Batch of {n} dreams (with --eval), {jobs} in parallel: {float(t1) - float(t0):.0f} s wall, "
                         f"{(float(t1) - float(t0)) / int(n) * int(jobs):.2f} s per dream per job.")
    return "\n".join(L) + "\n"


# ---------- pictures ----------

def sample_surface(V, F, n, rng):
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    cr = np.cross(b - a, c - a)
    area = np.linalg.norm(cr, axis=1)
    ok = area > 0
    a, b, c, cr, area = a[ok], b[ok], c[ok], cr[ok], area[ok]
    idx = rng.choice(len(area), n, p=area / area.sum())
    u, v = rng.random(n), rng.random(n)
    flip = u + v > 1
    u[flip], v[flip] = 1 - u[flip], 1 - v[flip]
    P = a[idx] + u[:, None] * (b[idx] - a[idx]) + v[:, None] * (c[idx] - a[idx])
    N = cr[idx] / area[idx, None]
    return P, N


def splat(P, N, K, w, h, color):
    """Z-buffered point splat of camera-frame points P (mm) with normals N: RGB image, mask."""
    img = np.full((h, w, 3), 255, np.uint8)
    z = P[:, 2]
    ok = z > 1
    P, N, z = P[ok], N[ok], z[ok]
    u = np.round(K[0, 0] * P[:, 0] / z + K[0, 2]).astype(int)
    v = np.round(K[1, 1] * P[:, 1] / z + K[1, 2]).astype(int)
    shade = np.abs(np.sum(N * P, 1)) / np.linalg.norm(P, axis=1)
    mask = np.zeros((h, w), bool)
    zbuf = np.full(h * w, np.inf)
    flat = img.reshape(-1, 3)
    base = np.array(color, float)[None, :]
    for du in (0, 1):  # 2×2 splats fill the gaps between samples; the nearest wins
        for dv in (0, 1):
            uu, vv = u + du, v + dv
            inside = (uu >= 0) & (uu < w) & (vv >= 0) & (vv < h)
            pix, zi, si = vv[inside] * w + uu[inside], z[inside], shade[inside]
            order = np.argsort(zi, kind="stable")
            _, first = np.unique(pix[order], return_index=True)
            sel = order[first]
            pidx, zsel, s = pix[sel], zi[sel], si[sel]
            closer = zsel < zbuf[pidx]
            pidx, zsel, s = pidx[closer], zsel[closer], s[closer]
            zbuf[pidx] = zsel
            flat[pidx] = np.clip((0.25 + 0.75 * s)[:, None] * base, 0, 255).astype(np.uint8)
            mask.reshape(-1)[pidx] = True
    return img, mask


def outline(mask):
    m = mask
    inner = m.copy()
    inner[1:, :] &= m[:-1, :]; inner[:-1, :] &= m[1:, :]; inner[:, 1:] &= m[:, :-1]; inner[:, :-1] &= m[:, 1:]
    e = m & ~inner
    e2 = e.copy()  # 2 px thick
    e2[1:, :] |= e[:-1, :]; e2[:, 1:] |= e[:, :-1]
    return e2


def bbox(masks, w, h, margin=0.2):
    ys, xs = np.nonzero(np.any(np.stack(masks), 0))
    if len(xs) == 0:
        return 0, 0, w, h
    x0, x1, y0, y1 = xs.min(), xs.max(), ys.min(), ys.max()
    c = ((x0 + x1) / 2, (y0 + y1) / 2)
    s = max(x1 - x0, y1 - y0) * (1 + 2 * margin) / 2 + 4
    return int(c[0] - s), int(c[1] - s), int(c[0] + s), int(c[1] + s)


def crop(img, box, size=240):
    from PIL import Image
    pil = Image.fromarray(img)
    return pil.crop(box).resize((size, size), Image.BILINEAR)


def picture(out, r, path):
    from PIL import Image, ImageDraw
    s, k = r["scene"], r["k"]
    scene = os.path.join(out, "scenes", s)
    rgb = np.array(Image.open(os.path.join(scene, "rgb", f"{k:06d}.png")).convert("RGB"))
    h, w = rgb.shape[:2]
    mask = np.array(Image.open(os.path.join(scene, "mask_visib", f"{k:06d}_000000.png"))) > 0
    K = scene_K(scene, k)
    rng = np.random.default_rng(0)
    Vg, Fg = read_ply(os.path.join(scene, "models", "obj_000001.ply"))
    Rg, tg = scene_gt(scene, k)
    Pg, Ng = sample_surface(Vg, Fg, 250000, rng)
    Pg, Ng = Pg @ Rg.T + tg, Ng @ Rg.T
    run = os.path.join(out, "runs", s, str(k))
    have_dream = os.path.exists(os.path.join(run, "mesh.ply"))
    if have_dream:
        Vd, Fd = read_ply(os.path.join(run, "mesh.ply"))
        Rd, td = read_pose_csv(os.path.join(run, "pose.csv"))
        Pd, Nd = sample_surface(Vd, Fd, 250000, rng)
        Pd, Nd = Pd @ Rd.T + td, Nd @ Rd.T
    ORANGE, GREEN = (235, 140, 40), (60, 170, 80)
    panels, titles = [], []
    over = rgb.copy()
    over[outline(mask)] = (255, 0, 0)
    box = bbox([mask], w, h)
    panels.append(crop(over, box)); titles.append("input, gt mask")
    ig, mg = splat(Pg, Ng, K, w, h, GREEN)
    if have_dream:
        idr, md = splat(Pd, Nd, K, w, h, ORANGE)
        box2 = bbox([mg, md], w, h)
        panels.append(crop(idr, box2)); titles.append("dream, input view")
    panels.append(crop(ig, box2 if have_dream else box)); titles.append("GT model, input view")
    # Side views about the GT model's centre: from the right (input camera on the left of the
    # panel) and from above (input camera at the bottom); dream shaded, GT outline in green.
    c = 0.5 * (Pg.min(0) + Pg.max(0))
    for name, R in [("from the right (camera left)", np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0]], float)),
                    ("from above (camera below)", np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]], float))]:
        Gs, GNs = (Pg - c) @ R.T + c, Ng @ R.T
        _, mgs = splat(Gs, GNs, K, w, h, GREEN)
        if have_dream:
            Ds, DNs = (Pd - c) @ R.T + c, Nd @ R.T
            ids, mds = splat(Ds, DNs, K, w, h, ORANGE)
        else:
            ids, mds = np.full((h, w, 3), 255, np.uint8), np.zeros((h, w), bool)
        ids[outline(mgs)] = GREEN
        panels.append(crop(ids, bbox([mgs, mds], w, h))); titles.append(name)
    W = 240
    sheet = Image.new("RGB", (W * len(panels), W + 40), "white")
    d = ImageDraw.Draw(sheet)
    for i, (p, t) in enumerate(zip(panels, titles)):
        sheet.paste(p, (i * W, 20))
        d.text((i * W + 4, 4), t, fill=(0, 0, 0))
    d.text((4, W + 24), f"{label(r)} {r['pose']} elev {r['elev']} azim {r['azim']}: CD {fmt(r['cd'], 1)} F {fmt(r['f'])} "
           f"ext err {'/'.join(fmt(100 * e, 0) for e in r['ext_err'])} % depth ratio {fmt(r.get('depth_ratio', float('nan')))} "
           f"back {r['hull_back']}", fill=(0, 0, 0))
    sheet.save(path)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--az-step", type=int, default=1)
    ap.add_argument("--worst", type=int, default=5)
    ap.add_argument("--no-pictures", action="store_true")
    a = ap.parse_args()
    rows, missing = collect(a.out, a.az_step)
    if not rows:
        print("no views yet"); return
    with open(os.path.join(a.out, "views.csv"), "w") as f:
        keys = ["scene", "set", "name", "id", "half", "pose", "k", "elev", "azim", "rc", "status", "cd", "f",
                "ext_worst", "ext_ok", "depth_ratio", "width_ratio", "height_ratio", "hull_back", "footprint",
                "axis_push_mm", "dream_ms"]
        f.write(",".join(keys + ["ext_err_x", "ext_err_y", "ext_err_z"]) + "\n")
        for r in rows:
            f.write(",".join(str(r.get(k, "")) for k in keys) + "," + ",".join(str(e) for e in r["ext_err"]) + "\n")
    worst_list = []
    if not a.no_pictures:
        os.makedirs(os.path.join(a.out, "worst"), exist_ok=True)
        seen = set()
        for r in sorted(rows, key=lambda r: -r["cd"]):
            if (r["set"], r["name"]) in seen:
                continue
            seen.add((r["set"], r["name"]))
            png = os.path.join(a.out, "worst", f"{len(worst_list) + 1:02d}_{r['scene']}_{r['k']}.png")
            try:
                picture(a.out, r, png)
            except Exception as ex:
                print(f"picture {png}: {ex}", file=sys.stderr)
            worst_list.append((r, png))
            if len(worst_list) == a.worst:
                break
    txt = tables(rows, missing, a.out, a.az_step, worst_list)
    open(os.path.join(a.out, "tables.md"), "w").write(txt)
    print(txt)


if __name__ == "__main__":
    main()
