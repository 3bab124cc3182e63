# Sourced by the bench tables: settings, and one noisy 300-frame `synth orbit` scene per YCB mesh in
# ../shared/data, made once under $OUT/<name>/scene. Sets OUT ROOT H DATA FRAMES and NAMES (the names made).
OUT=${1:-/tmp/pipeline_bench}
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
H=${HIPPO:-$ROOT/build/hippo}
DATA=${HIPPO_DATA_DIR:-$ROOT/../shared/data}
FRAMES=${FRAMES:-300}
mkdir -p "$OUT"
NAMES=()
for m in "$DATA"/ycb_textured/*/*_textured.obj "$DATA"/ycb_textured/*/textured_simple_reoriented.obj \
    "$DATA/ycbv_models/obj_000015.ply"; do
  [[ -f $m ]] || continue
  name=$(basename "$(dirname "$m")"); [[ $m == *obj_000015.ply ]] && name=035_power_drill
  [[ -d $OUT/$name/scene ]] || "$H" synth --mesh "$m" --trajectory orbit --frames "$FRAMES" --noise \
      --out "$OUT/$name/scene" >/dev/null
  NAMES+=("$name")
done
