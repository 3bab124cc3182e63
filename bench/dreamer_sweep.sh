#!/usr/bin/env bash
# Dreamer viewpoint sweep (issue 19): every mesh in ../shared/data (YCB textured, YCB-V, LINEMOD;
# YCB-V and LINEMOD painted with `synth --paint` as in bench/generalisation.sh), standing upright
# and with the up axis laid horizontal (`synth --pose side`: tall objects lie on their broadest
# side, flat ones stand on their long edge), rendered with D435-like noise as single
# views (`synth --trajectory views`: azimuth every 30°, elevations 15°, 35°, 60°; 36 frames per
# scene), then `hippo dream --mask gt --eval` on every view. Per view: CD ×10³, F-score at 5 mm
# and the extent error along the model's own axes (dream --eval's extent_rel_err_model_axes).
# Objects are split by the parity of their id (YCB number, BOP obj id) as in generalisation.sh:
# choose defaults on the even half ("tuning"), report both (odd = "held-out").
# Writes OUT/tables.md (per object, per half, per pose and elevation, the worst views),
# OUT/views.csv (one row per view) and OUT/worst/*.png (the five worst views, see
# bench/dreamer_sweep.py). Resumable: a view whose OUT/views/SCENE/K.rc exists is not run again.
# Usage: bench/dreamer_sweep.sh [OUT=/tmp/dreamer_sweep]
#   Env: HIPPO (binary), HIPPO_DATA_DIR, OBJECTS (default all, e.g. "ycb:004_sugar_box ycbv:1 lm:5"),
#        POSES ("upright side"), AZ_STEP (1: every 30°; 2: every 60°, the quick subset),
#        JOBS (parallel dreams, 2), NICE (10), TABLE_ONLY=1 (only re-make the tables and pictures).
# Runtime on 2 cores: ~6 min of scenes, then ~0.5–1 s per dream (2,160 views at AZ_STEP=1).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SRC_BIN=${HIPPO:-$ROOT/build/hippo}
DATA=${HIPPO_DATA_DIR:-$ROOT/../shared/data}
OUT=${1:-/tmp/dreamer_sweep}
POSES=${POSES:-"upright side"}
AZ_STEP=${AZ_STEP:-1}
JOBS=${JOBS:-2}
NICE=${NICE:-10}
AZIMUTHS=12 ELEVATIONS=15,35,60 NEL=3
source "$ROOT/bench/objects.sh"
mkdir -p "$OUT"/{bin,scenes,views,runs,logs}
if [[ -z ${TABLE_ONLY:-} ]]; then
  # Private copy of the binary: a rebuild in the tree during the run cannot change it.
  # A resumed run keeps the copy it started with (delete OUT/bin/hippo to take a new one).
  [[ -x $OUT/bin/hippo ]] || cp "$SRC_BIN" "$OUT/bin/hippo"
  H=$OUT/bin/hippo
  [[ -f $OUT/git_state.txt ]] || { echo "binary: $SRC_BIN ($(stat -c %y "$SRC_BIN"), md5 $(md5sum < "$H" | cut -c1-32))"
    (cd "$ROOT" && git rev-parse HEAD && git status --short); } > "$OUT/git_state.txt" 2>&1 || true

  echo "== scenes ($(date -u +%T))"
  JOBLIST=$OUT/jobs.txt
  : > "$JOBLIST"
  for o in $OBJECTS; do
    object_mesh "$o"
    for pose in $POSES; do
      s=${set_}_${name}_$pose
      S=$OUT/scenes/$s
      if [[ ! -d $S ]]; then
        nice -n "$NICE" "$H" synth "${mesh[@]}" --trajectory views --azimuths $AZIMUTHS --elevations $ELEVATIONS \
          --pose "$pose" --noise --out "$S" > "$OUT/logs/synth_$s.json" 2> "$OUT/logs/synth_$s.err" ||
          { echo "$o $pose: synth failed" >&2; continue; }
      fi
      echo "$set_ $name $id $pose" > "$OUT/views/$s.meta"
      mkdir -p "$OUT/views/$s"
      for ((e = 0; e < NEL; ++e)); do
        for ((a = 0; a < AZIMUTHS; a += AZ_STEP)); do
          k=$((e * AZIMUTHS + a))
          [[ -f $OUT/views/$s/$k.rc ]] && continue
          echo "nice -n $NICE \"$H\" dream --scene \"$S\" --im-id $k --mask gt --eval --out \"$OUT/runs/$s/$k\" > \"$OUT/views/$s/$k.json\" 2> \"$OUT/views/$s/$k.err\"; echo \$? > \"$OUT/views/$s/$k.rc.tmp\" && mv \"$OUT/views/$s/$k.rc.tmp\" \"$OUT/views/$s/$k.rc\"" >> "$JOBLIST"
        done
      done
    done
  done
  n=$(wc -l < "$JOBLIST")
  echo "== $n dream runs, $JOBS in parallel ($(date -u +%T))"
  t0=$(date +%s.%N)
  [[ $n -gt 0 ]] && xargs -d '\n' -P "$JOBS" -n 1 bash -c < "$JOBLIST"
  t1=$(date +%s.%N)
  echo "$n $t0 $t1 $JOBS" >> "$OUT/logs/dream_batches.txt"
  echo "== dreams done ($(date -u +%T))"
fi
/usr/bin/python3 "$ROOT/bench/dreamer_sweep.py" "$OUT" --az-step "$AZ_STEP"
