#!/usr/bin/env bash
# Dreamer (hippo dream) measurement tables: single-frame prior quality, real YCB-V frames,
# scale recovery, per-step timing. Usage: bench/dreamer_table.sh [OUT=/tmp/dreamer_bench]
# Env: JOBS (parallel dream runs, default 2), HIPPO (binary, default build/hippo next to this script).
# Writes OUT/tables.md (markdown), OUT/json/*.json (one CLI answer per run), OUT/runs/* (meshes).
# Runtime ~10 min on 2 cores.
set -euo pipefail
OUT=${1:-/tmp/dreamer_bench}
JOBS=${JOBS:-2}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SRC_BIN=${HIPPO:-$ROOT/build/hippo}
PY=/usr/bin/python3
DATA=${HIPPO_DATA_DIR:-$ROOT/../shared/data}
REAL=$DATA/ycbv_real
MODELS=$DATA/ycbv_models
declare -A MESH=(
  [sugar]=$DATA/ycb_textured/004_sugar_box/004_sugar_box_textured.obj
  [mustard]=$DATA/ycb_textured/006_mustard_bottle/006_mustard_bottle_textured.obj
  [drill]=$MODELS/obj_000015.ply
)
OBJS="sugar mustard drill"
SCALES="0.1 0.19307 0.37276 0.71969 1.38950 2.68270 5.17947 10"   # 10^(-1+2i/7), i=0..7
SEEDS="1 2 3 4 5 6 7 8"

mkdir -p "$OUT"/{bin,scenes,json,runs}
# Private copy of the binary: a rebuild in the tree during the run cannot change it.
cp "$SRC_BIN" "$OUT/bin/hippo"
H=$OUT/bin/hippo
{ echo "binary: $SRC_BIN ($(stat -c %y "$SRC_BIN"), md5 $(md5sum < "$H" | cut -c1-32))"
  echo "tree $ROOT (HEAD and uncommitted files; only meaningful when the binary was built from it):"
  (cd "$ROOT" && git rev-parse HEAD && git status --short); } > "$OUT/git_state.txt" 2>&1 || true

echo "== scenes"
for o in $OBJS; do
  [ -d "$OUT/scenes/$o" ] || "$H" synth --mesh "${MESH[$o]}" --trajectory loop16 --out "$OUT/scenes/$o" > /dev/null
  [ -d "$OUT/scenes/${o}_noise" ] || "$H" synth --mesh "${MESH[$o]}" --trajectory loop16 --noise --out "$OUT/scenes/${o}_noise" > /dev/null
done
[ -d "$OUT/scenes/s640" ] || "$H" synth --mesh "${MESH[sugar]}" --trajectory orbit --frames 4 --out "$OUT/scenes/s640" > /dev/null

# One dream run per line: NAME ARGS... ; JSON answer in json/NAME.json, exit code in json/NAME.rc
JOBLIST=$OUT/jobs.txt
: > "$JOBLIST"
job() {  # job NAME dream-args...
  local name=$1; shift
  local q; q=$(printf '%q ' "$@")
  echo "\"$H\" dream $q --out \"$OUT/runs/$name\" > \"$OUT/json/$name.json\" 2> \"$OUT/json/$name.err\"; echo \$? > \"$OUT/json/$name.rc\"" >> "$JOBLIST"
}
ext_prior() {  # ext_prior SCENE SCALE SEED
  echo "$H standin-prior --scene $1 --im-id 0 --obj-id 1 --scale $2 --seed $3"
}

# 1. single-frame prior quality (loop16 frame 0)
for o in $OBJS; do
  S=$OUT/scenes/$o
  for v in hull mirror-auto mirror-rect raw; do
    job "t1_${o}_${v}_sdf" --scene "$S" --im-id 0 --obj-id 1 --eval --variant "$v"
  done
  job "t1_${o}_mirror-auto_poisson" --scene "$S" --im-id 0 --obj-id 1 --eval --variant mirror-auto --mesher poisson
  job "t1_${o}_raw_poisson" --scene "$S" --im-id 0 --obj-id 1 --eval --variant raw --mesher poisson
  job "t1_${o}_external_sdf" --scene "$S" --im-id 0 --obj-id 1 --eval --prior external --prior-cmd "$(ext_prior "$S" 3.7 1)"
  job "t1_${o}_hull_noise" --scene "$OUT/scenes/${o}_noise" --im-id 0 --obj-id 1 --eval --variant hull
done
# 2. real frames, every object, gt masks
for im in 1 2; do
  for id in $($PY -c "import json;print(' '.join(str(o['obj_id']) for o in json.load(open('$REAL/scene_gt.json'))['$im']))"); do
    m=$(printf '%s/obj_%06d.ply' "$MODELS" "$id")
    for v in hull raw; do
      job "t2_${im}_${id}_${v}" --scene "$REAL" --im-id "$im" --obj-id "$id" --mask gt --model "$m" --eval --variant "$v"
    done
    job "t2_${im}_${id}_external" --scene "$REAL" --im-id "$im" --obj-id "$id" --mask gt --model "$m" --eval --prior external \
        --prior-cmd "$H standin-prior --scene $REAL --im-id $im --obj-id $id --model $m --scale 3.7 --seed 1"
  done
done
# 3. scale recovery with the external stand-in prior
for o in $OBJS; do
  S=$OUT/scenes/$o
  for s in $SCALES; do for k in $SEEDS; do
    job "t3_${o}_${s}_${k}_sor" --scene "$S" --im-id 0 --obj-id 1 --prior external --prior-cmd "$(ext_prior "$S" "$s" "$k")"
    job "t3_${o}_${s}_${k}_nosor" --scene "$S" --im-id 0 --obj-id 1 --no-sor --prior external --prior-cmd "$(ext_prior "$S" "$s" "$k")"
  done; done
done
echo "== $(wc -l < "$JOBLIST") dream runs, $JOBS in parallel"
xargs -d '\n' -P "$JOBS" -n 1 bash -c < "$JOBLIST"

# 4. timing: sequential (nothing else of ours running), 5 repeats each, 640x480 frames
echo "== timing"
for r in 1 2 3 4 5; do
  "$H" dream --scene "$REAL" --im-id 2 --obj-id 3 --mask gt --out "$OUT/runs/t4_real_$r" > "$OUT/json/t4_real_$r.json"
  "$H" dream --scene "$OUT/scenes/s640" --im-id 0 --obj-id 1 --out "$OUT/runs/t4_s640_$r" > "$OUT/json/t4_s640_$r.json"
done

echo "== tables"
$PY - "$OUT" "$REAL" "$MODELS" "$SCALES" <<'EOF'
import json, sys, os, glob, numpy as np
out, real, models, scales = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4].split()
J = lambda n: (json.load(open(f"{out}/json/{n}.json")) if os.path.getsize(f"{out}/json/{n}.json") else None)
def rc(n): return open(f"{out}/json/{n}.rc").read().strip()
def cd(n):
    try:
        d = J(n)
    except Exception:
        return f"err rc={rc(n)}"
    if d is None or d.get("status") != "ok": return f"fail({d and d.get('status')})"
    return f"{d['eval']['chamfer_x1e3']:.2f}"
def ext(n):
    d = J(n); return "" if not d or "mesh" not in d else "×".join(f"{e:.0f}" for e in d["mesh"]["obb_extent_mm_sorted"])
L = []
objs = ["sugar", "mustard", "drill"]
names = {"sugar": "sugar box", "mustard": "mustard", "drill": "power drill"}
L.append("## 1. Single-frame prior quality, CD×10³ (loop16 frame 0, 512×512)\n")
rows = [("hull (default, sdf n/a: meshes itself)", "hull_sdf"), ("mirror-auto, sdf", "mirror-auto_sdf"),
        ("mirror-auto, poisson", "mirror-auto_poisson"), ("mirror-rect, sdf", "mirror-rect_sdf"),
        ("raw, sdf", "raw_sdf"), ("raw, poisson", "raw_poisson"),
        ("external stand-in s=3.7 seed 1", "external_sdf"), ("hull, D435 noise scene", "hull_noise")]
L.append("| variant | " + " | ".join(names[o] for o in objs) + " |")
L.append("|---|" + "---:|" * len(objs))
for label, key in rows:
    L.append(f"| {label} | " + " | ".join(cd(f"t1_{o}_{key}") for o in objs) + " |")
L.append("| paper HIPPo single-frame | 3.10 | 3.12 | 3.53 |")
L.append("| paper BundleSDF | 4.48 | 5.62 | 6.19 |")
L.append("\nMesh size: sorted sides of its minimum-volume OBB [mm]:\n")
L.append("| variant | " + " | ".join(names[o] for o in objs) + " |")
L.append("|---|" + "---|" * len(objs))
for label, key in rows:
    L.append(f"| {label} | " + " | ".join(ext(f"t1_{o}_{key}") for o in objs) + " |")

# 2. real frames
def ply_vertices(p):
    with open(p, "rb") as f:
        props, n, cur, fmt = [], 0, "", ""
        while True:
            l = f.readline().decode().strip()
            if l.startswith("format"): fmt = l.split()[1]
            if l.startswith("element"): cur = l.split()[1]; n = int(l.split()[2]) if cur == "vertex" else n
            if l.startswith("property") and cur == "vertex" and "list" not in l: props.append((l.split()[2], l.split()[1]))
            if l == "end_header": break
        tm = {"float": "<f4", "double": "<f8", "uchar": "u1", "int": "<i4"}
        dt = np.dtype([(a, tm[b]) for a, b in props])
        a = np.frombuffer(f.read(n * dt.itemsize), dtype=dt, count=n)
        return np.stack([a["x"], a["y"], a["z"]], 1).astype(float)
info = json.load(open(f"{models}/models_info.json"))
gt = json.load(open(f"{real}/scene_gt.json"))
L.append("\n## 2. Real YCB-V frames (gt masks), CD×10³ and recovered size\n")
L.append("extent ratio = sorted mesh OBB sides / sorted models_info size; 'GT-frame' = mesh AABB after mapping it "
         "into the BOP model frame with the estimated and GT poses (same axes as models_info).\n")
L.append("'vs GT OBB' = sorted mesh OBB sides / sorted OBB sides of the GT model by the same method (models_info sizes "
         "are axis-aligned in the model frame, which for the gelatin box is turned against its faces).\n")
L.append("'stand-in' = the external stand-in prior (the GT model at unknown scale 3.7, seed 1, with noise and outliers) through "
         "the job protocol and scale recovery; 'scale err' = |recovered / 3.7 − 1|.\n")
L.append("The verdict '≤10%' is on the GT-frame ratios: models_info sizes are the extents along the model's own axes, "
         "and only the GT-frame comparison measures along the same axes (it carries the GT pose's own misfit to the "
         "real depth, a few mm). The sorted-OBB comparison is shown beside it.\n")
L.append("| im | obj | CD hull | CD raw | CD stand-in | stand-in scale err | size (mm, sorted) | hull extent (sorted) | ratios | max dev | GT OBB (sorted) | max dev vs GT OBB | GT-frame ratios (x,y,z) | GT-frame max dev | ≤10% | raw max dev |")
L.append("|---|---|---:|---:|---:|---:|---|---|---|---:|---|---:|---|---:|---|---:|")
for im in ["1", "2"]:
    for g in gt[im]:
        i = g["obj_id"]; nh, nr = f"t2_{im}_{i}_hull", f"t2_{im}_{i}_raw"
        size = np.array([info[str(i)][k] for k in ("size_x", "size_y", "size_z")])
        d = J(nh); dr = J(nr)
        e = np.sort(np.array(d["mesh"]["obb_extent_mm_sorted"])); r = e / np.sort(size); dev = np.abs(r - 1).max() * 100
        er = np.sort(np.array(dr["mesh"]["obb_extent_mm_sorted"])) / np.sort(size); devr = np.abs(er - 1).max() * 100
        # GT-frame AABB
        row = open(f"{out}/runs/{nh}/pose.csv").read().splitlines()[1].split(",")
        R = np.array(row[4].split(), float).reshape(3, 3); t = np.array(row[5].split(), float)
        Rg = np.array(g["cam_R_m2c"]).reshape(3, 3); tg = np.array(g["cam_t_m2c"])
        v = (ply_vertices(f"{out}/runs/{nh}/mesh.ply") @ R.T + t - tg) @ Rg
        rg = (v.max(0) - v.min(0)) / size; devg = np.abs(rg - 1).max() * 100
        go = np.array(d["eval"]["gt_obb_extent_mm_sorted"]); devo = np.abs(e / go - 1).max() * 100
        dx = J(f"t2_{im}_{i}_external")
        ext_cd = f"{dx['eval']['chamfer_x1e3']:.2f}" if dx and "eval" in dx else f"err rc={rc(f't2_{im}_{i}_external')}"
        ext_se = f"{abs(dx['scale_s'] / 3.7 - 1) * 100:.2f}%" if dx and "eval" in dx else "—"
        L.append(f"| {im} | {i} | {d['eval']['chamfer_x1e3']:.2f} | {dr['eval']['chamfer_x1e3']:.2f} | {ext_cd} | {ext_se} | "
                 f"{'×'.join(f'{x:.0f}' for x in np.sort(size))} | {'×'.join(f'{x:.0f}' for x in e)} | "
                 f"{' '.join(f'{x:.2f}' for x in r)} | {dev:.0f}% | "
                 f"{'×'.join(f'{x:.0f}' for x in go)} | {devo:.0f}% | "
                 f"{' '.join(f'{x:.2f}' for x in rg)} | {devg:.1f}% | {'yes' if devg <= 10 else 'NO'} | {devr:.0f}% |")

# 3. scale recovery
L.append("\n## 3. Scale recovery |scale_s/s − 1| (external stand-in, 8 scales 10^(-1..1) × seeds 1..8)\n")
L.append("| object | SOR | mean % | max % | worst (s, seed) | runs ok | ≤2% all |")
L.append("|---|---|---:|---:|---|---:|---|")
per_scale = {}
for o in objs:
    for m in ["sor", "nosor"]:
        errs = []; worst = None; bad = 0
        for s in scales:
            for k in range(1, 9):
                n = f"t3_{o}_{s}_{k}_{m}"
                try: d = J(n)
                except Exception: d = None
                if not d or d.get("status") != "ok": bad += 1; continue
                e = abs(d["scale_s"] / float(s) - 1) * 100; errs.append(e)
                per_scale.setdefault((o, m, s), []).append(e)
                if worst is None or e > worst[0]: worst = (e, s, k)
        errs = np.array(errs)
        L.append(f"| {names[o]} | {'on' if m == 'sor' else 'off'} | {errs.mean():.2f} | {errs.max():.2f} | "
                 f"s={worst[1]} seed {worst[2]} | {len(errs)}/{len(errs) + bad} | {'yes' if errs.max() <= 2 else 'NO'} |")
L.append("\nMean % per scale (SOR on):\n")
L.append("| object | " + " | ".join(scales) + " |"); L.append("|---|" + "---:|" * len(scales))
for o in objs:
    L.append(f"| {names[o]} | " + " | ".join(f"{np.mean(per_scale[(o, 'sor', s)]):.2f}" for s in scales) + " |")

# 4. timing
L.append("\n## 4. Timing, hull dream, median of 5 runs [ms] (budget 500 ms total)\n")
runs = {k: [J(f"t4_{k}_{r}")["timings_ms"] for r in range(1, 6)] for k in ["real", "s640"]}
steps = sorted({s for k in runs for t in runs[k] for s in t}, key=lambda s: (s == "total", s))
L.append("| step | ycbv_real im 2 obj 3 (640×480) | synth orbit sugar im 0 (640×480) |"); L.append("|---|---:|---:|")
for s in steps:
    L.append(f"| {s} | " + " | ".join(f"{np.median([t.get(s, np.nan) for t in runs[k]]):.1f}" for k in ["real", "s640"]) + " |")
txt = "\n".join(L) + "\n"
open(f"{out}/tables.md", "w").write(txt); print(txt)
EOF
