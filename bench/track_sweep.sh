#!/usr/bin/env bash
# A sweep of tracker settings on the scenes of bench/generalisation.sh (issue 18), split by the
# parity of the object id: pick on the even half, read the odd half. Each setting is
# `track-only --init gt --gt-mask` with the GT mesh; prints the median and worst ADD AUC (and the
# median ADD-S AUC) per half and sequence, and the median tracking time per frame.
# Usage: bench/track_sweep.sh [GEN_OUT=/tmp/generalisation]
#   Env: HIPPO, SETTINGS (';'-separated track-only flag sets), HALVES ("even odd")
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
H=${HIPPO:-$ROOT/build/hippo}
GEN=${1:-/tmp/generalisation}
SETTINGS=${SETTINGS:-"--velocity-gain 0.5;--velocity-gain 1.0;--iterations 4 --velocity-gain 0.5;--iterations 4 --velocity-gain 0.8;--iterations 4 --velocity-gain 1.0"}
HALVES=${HALVES:-"even odd"}
IFS=';' read -r -a sets <<<"$SETTINGS"
for d in "$GEN"/*/*/; do
  [[ -f $d/id ]] || continue
  half=odd; (($(cat "$d/id") % 2 == 0)) && half=even
  [[ " $HALVES " == *" $half "* ]] || continue
  for i in "${!sets[@]}"; do
    r=$d/sweep_$i
    [[ -f $r/eval.json ]] && continue
    # shellcheck disable=SC2086
    "$H" track-only --scene "$d/scene" --init gt --gt-mask ${sets[$i]} --out "$r" >/dev/null 2>&1 || true
    [[ -f $r/poses.csv ]] && "$H" eval poses --scene "$d/scene" --results "$r/poses.csv" >"$r/eval.json" 2>/dev/null || true
  done
done
/usr/bin/python3 - "$GEN" "$SETTINGS" "$HALVES" <<'PY'
import json, os, statistics as st, sys
gen, sets, halves = sys.argv[1], sys.argv[2].split(";"), sys.argv[3].split()
print("| half | sequence | setting | n | ADD AUC median / worst | ADD-S median | track ms median |")
print("|---|---|---|---|---|---|---|")
for half in halves:
    seqs = sorted({s for o in os.listdir(gen) for s in os.listdir(os.path.join(gen, o)) if os.path.isdir(os.path.join(gen, o, s))})
    for seq in seqs:
        for i, flags in enumerate(sets):
            add, adds, ms = [], [], []
            for o in sorted(os.listdir(gen)):
                d = os.path.join(gen, o, seq)
                if not os.path.exists(os.path.join(d, "id")):
                    continue
                if (int(open(os.path.join(d, "id")).read()) % 2 == 0) != (half == "even"):
                    continue
                f = os.path.join(d, "sweep_%d" % i, "eval.json")
                e = json.load(open(f)) if os.path.exists(f) else {"add_auc": 0.0, "adds_auc": 0.0}
                add.append(e["add_auc"]), adds.append(e["adds_auc"])
                t = os.path.join(d, "sweep_%d" % i, "timings.json")
                if os.path.exists(t):
                    ms.append(st.median(json.load(open(t))["per_frame_ms"]))
            if add:
                print("| %s | %s | `%s` | %d | %.1f / %.1f | %.1f | %.2f |" % (half, seq, flags.strip(), len(add), st.median(add),
                      min(add), st.median(adds), st.median(ms) if ms else float("nan")))
PY
