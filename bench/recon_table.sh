#!/usr/bin/env bash
# Mesh update against the measurement-only baseline on every mesh in ../shared/data (issue 19 item 3):
# `hippo bench recon` (loop16, CD x1e3 after 1/4/8/12/16 frames, Open3D TSDF of the same masked views),
# split by id parity (even: tuning, odd: held out). Usage: bench/recon_table.sh [OUT=/tmp/recon_table]
# Env: POSES (gt|tracked, default gt), HIPPO (binary), OBJECTS (see objects.sh), EXTRA (more bench args).
# Writes OUT/json/<object>.json and OUT/tables.md. ~4 s an object with GT poses.
set -euo pipefail
OUT=${1:-/tmp/recon_table}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
DATA=${HIPPO_DATA_DIR:-$ROOT/../shared/data}
POSES=${POSES:-gt}
mkdir -p "$OUT"/{bin,json}
cp "${HIPPO:-$ROOT/build/hippo}" "$OUT/bin/hippo"   # a rebuild during the run cannot change it
source "$ROOT/bench/objects.sh"
for o in $OBJECTS; do
  object_mesh "$o"
  f=$OUT/json/${set_}_$name.json
  [[ -s $f ]] && continue
  # shellcheck disable=SC2086
  "$OUT/bin/hippo" bench recon "${mesh[0]}" "${mesh[1]}" --poses "$POSES" ${EXTRA:-} > "$f.tmp" 2> "$OUT/json/${set_}_$name.err" \
    && mv "$f.tmp" "$f" || echo "failed: $o (see $OUT/json/${set_}_$name.err)"
done
/usr/bin/python3 - "$OUT" <<'PY'
import json, sys, glob, os, statistics as st
out = sys.argv[1]
rows = []
for f in sorted(glob.glob(f"{out}/json/*.json")):
    j = json.load(open(f))
    name = os.path.basename(f)[:-5]
    num = int(name.split("_")[1][:3]) if name.startswith("ycb_") else int(name.split("_")[1])
    cd = {r["frames"]: r["cd_x1e3"] for r in j["rows"]}
    ts = {r["frames"]: r.get("tsdf_cd_x1e3", float("nan")) for r in j["rows"]}
    gated = sum(1 for r in j["rows"] if r.get("gate") and not r["gate"]["accepted"])
    ks = sorted(cd)
    growth = max([cd[b] / cd[a] - 1 for a, b in zip(ks, ks[1:])] + [0])
    rows.append((num % 2, name, cd, ts, growth, gated))
with open(f"{out}/tables.md", "w") as w:
    for half, label in ((0, "even (tuning)"), (1, "odd (held out)")):
        sel = [r for r in rows if r[0] == half]
        if not sel: continue
        w.write(f"\n### {label}\n\n| object | " + " | ".join(f"{k}" for k in sorted(sel[0][2])) +
                " | TSDF 16 | ratio 16 | max growth | gated | pass |\n|---" * 1 + "|---" * (len(sel[0][2]) + 5) + "|\n")
        npass = 0
        for _, name, cd, ts, g, gated in sel:
            k = max(cd)
            ratio = cd[k] / ts[k]
            ok = cd[k] <= 3.0 and ratio <= 1.2 and g <= 0.05
            npass += ok
            w.write(f"| {name} | " + " | ".join(f"{cd[x]:.2f}" for x in sorted(cd)) +
                    f" | {ts[k]:.2f} | {ratio:.2f} | {100*g:.0f} % | {gated} | {'yes' if ok else 'no'} |\n")
        med = st.median(r[2][max(r[2])] for r in sel)
        w.write(f"\n{npass} of {len(sel)} pass (<= 3.0, <= 1.2x TSDF, growth <= 5 %); median CD at 16: {med:.2f}\n")
print(open(f"{out}/tables.md").read())
PY
