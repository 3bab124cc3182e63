#!/usr/bin/python3
"""Writes the seed corpora of fuzz/corpus/ (run by hand; the files are committed).

Small, valid inputs that reach every branch a parser has: ASCII and binary PLY
(both byte orders, colours, normals, BOP texture_u/v + TextureFile, polygons),
OBJ + MTL (vt/vn, negative indices, map_Kd options, vertex colours), each BOP
JSON, the results CSV, PNG (grey, grey+alpha, RGB, RGBA, palette, 16-bit) and
JPEG, and an external prior's output folder. Needs PIL (Debian's python3-pil).
"""
import io
import json
import os
import struct

from PIL import Image

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")


def put(target, name, data):
    os.makedirs(os.path.join(ROOT, target), exist_ok=True)
    with open(os.path.join(ROOT, target, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


TETRA = [(0, 0, 0), (30, 0, 0), (0, 30, 0), (0, 0, 30)]
FACES = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def ply_ascii():
    h = ("ply\nformat ascii 1.0\ncomment hippo seed\nelement vertex 4\n"
         "property float x\nproperty float y\nproperty float z\n"
         "property float nx\nproperty float ny\nproperty float nz\n"
         "property uchar red\nproperty uchar green\nproperty uchar blue\n"
         "element face 4\nproperty list uchar int vertex_indices\nend_header\n")
    body = "".join(f"{x} {y} {z} 0 0 1 {10*i} 200 30\n" for i, (x, y, z) in enumerate(TETRA))
    body += "".join(f"3 {a} {b} {c}\n" for a, b, c in FACES)
    return h + body


def ply_binary(order):  # order: '<' or '>'
    fmt = "binary_little_endian" if order == "<" else "binary_big_endian"
    h = (f"ply\nformat {fmt} 1.0\ncomment TextureFile texture.png\nelement vertex 4\n"
         "property float x\nproperty float y\nproperty float z\n"
         "property float texture_u\nproperty float texture_v\n"
         "element face 4\nproperty list uchar uint vertex_indices\nend_header\n").encode()
    b = b"".join(struct.pack(order + "5f", x, y, z, 0.25 * i, 0.5) for i, (x, y, z) in enumerate(TETRA))
    b += b"".join(struct.pack(order + "B3I", 3, *f) for f in FACES)
    return h + b


def ply_quad():
    return ("ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
            "property double z\nelement face 1\nproperty list uchar int vertex_index\nend_header\n"
            "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n")


def cloud(order, colours):
    h = ("ply\nformat %s 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
         % ("binary_little_endian" if order == "<" else "binary_big_endian"))
    if colours:
        h += "property uchar red\nproperty uchar green\nproperty uchar blue\n"
    h += "end_header\n"
    b = b""
    for i in range(3):
        b += struct.pack(order + "3f", 0.01 * i, 0.02, 0.5)
        if colours:
            b += bytes([50 * i, 100, 150])
    return h.encode() + b


put("ply", "ascii_mesh.ply", ply_ascii())
put("ply", "binary_le_textured.ply", ply_binary("<"))
put("ply", "binary_be_textured.ply", ply_binary(">"))
put("ply", "ascii_quad.ply", ply_quad())
put("ply", "binary_cloud.ply", cloud("<", True))

OBJ = ("mtllib m.mtl\nv 0 0 0\nv 0.03 0 0\nv 0 0.03 0\nv 0 0 0.03 \nvt 0 0\nvt 1 0\nvt 0 1\n"
       "vn 0 0 1\nusemtl skin\nf 1/1/1 3/3/1 2/2/1\nf 1/1 2/2 4/3\nf -4//1 -1//1 -2//1\nf 2 3 4\n")
MTL = "newmtl skin\nKd 0.8 0.2 0.1\nmap_Kd -s 1 1 1 texture.png \n"
put("obj", "textured.obj", OBJ + "\n@@MTL@@\n" + MTL)
put("obj", "solid_material.obj", OBJ + "\n@@MTL@@\n" + "newmtl skin\nKd 0.1 0.9 0.3\n")
put("obj", "vertex_colours.obj",
    "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 0 0 1 1 1 1\nf 1 2 3\nf 1 2 4 3\n")

K = [572.4, 0.0, 325.3, 0.0, 573.6, 242.0, 0.0, 0.0, 1.0]
R = [1, 0, 0, 0, 1, 0, 0, 0, 1]
put("bop_json", "scene_camera.json", b"\x00" + json.dumps(
    {"0": {"cam_K": K, "depth_scale": 0.1}, "3": {"cam_K": K, "depth_scale": 1.0}}).encode())
put("bop_json", "scene_gt.json", b"\x01" + json.dumps(
    {"0": [{"cam_R_m2c": R, "cam_t_m2c": [10, -20, 700], "obj_id": 5},
           {"cam_R_m2c": R, "cam_t_m2c": [0, 0, 900], "obj_id": 2}]}).encode())
put("bop_json", "scene_gt_info.json", b"\x02" + json.dumps(
    {"0": [{"bbox_obj": [10, 20, 30, 40], "bbox_visib": [12, 22, 20, 30], "px_count_all": 1200,
            "px_count_valid": 1100, "px_count_visib": 900, "visib_fract": 0.75}]}).encode())
put("bop_json", "models_info.json", b"\x03" + json.dumps(
    {"1": {"diameter": 102.1, "min_x": -37.9, "min_y": -38.8, "min_z": -45.9, "size_x": 75.9,
           "size_y": 77.6, "size_z": 91.8,
           "symmetries_discrete": [[-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]],
           "symmetries_continuous": [{"axis": [0, 0, 1], "offset": [0, 0, 0]}]}}).encode())

put("results_csv", "two_rows.csv",
    "scene_id,im_id,obj_id,score,R,t,time\n"
    "48,1,5,1,1 0 0 0 1 0 0 0 1,10.5 -20 700,0.012\n"
    "48,2,5,0.5,0 -1 0 1 0 0 0 0 1,11 -19 701,-1\r\n")


def image_bytes(img, fmt, **kw):
    buf = io.BytesIO()
    img.save(buf, fmt, **kw)
    return buf.getvalue()


rgb = Image.new("RGB", (5, 3))
rgb.putdata([(40 * i, 255 - 20 * i, 7 * i) for i in range(15)])
put("image", "rgb.png", b"\x00" + image_bytes(rgb, "PNG"))
put("image", "rgba.png", b"\x00" + image_bytes(rgb.convert("RGBA"), "PNG"))
put("image", "palette.png", b"\x00" + image_bytes(rgb.convert("P"), "PNG"))
put("image", "rgb.jpg", b"\x00" + image_bytes(rgb, "JPEG", quality=80))
put("image", "grey_progressive.jpg", b"\x02" + image_bytes(rgb.convert("L"), "JPEG", progressive=True))
put("image", "grey_alpha.png", b"\x02" + image_bytes(rgb.convert("LA"), "PNG"))
depth = Image.new("I;16", (4, 2))
depth.putdata([0, 700, 701, 65535, 1000, 0, 12, 3000])
put("image", "depth16.png", b"\x01" + image_bytes(depth, "PNG"))
put("image", "mask.png", b"\x02" + image_bytes(Image.new("L", (4, 4), 255), "PNG"))

put("prior_output", "two_clouds_meta.bin",
    cloud("<", True) + b"\n@@FILE@@\n" + cloud(">", False) + b"\n@@FILE@@\n" + b'{"model": "seed"}')
put("prior_output", "ascii_no_meta.bin",
    ("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
     "end_header\n0 0 1\n0.1 0 1\n\n@@FILE@@\n"
     "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
     "end_header\n0 0 1\n\n@@FILE@@\n").encode())
