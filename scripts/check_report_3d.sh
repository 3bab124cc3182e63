#!/usr/bin/env bash
# Checks that a run report's 3D view draws: screenshots REPORT_DIR/view3d.html
# in Debian's headless Chromium (WebGL on the CPU through SwiftShader: no GPU
# needed) and fails when the canvas is blank.
#
# The page (src/hippo/report/view3d.cpp) has a caption strip of --header px at
# the top (kView3dHeaderPx) and the canvas below it; the canvas part of the
# screenshot passes when it holds at least --min-colours distinct colours (an
# empty canvas has one; the demo's shaded, vertex-coloured mesh with its
# antialiased trajectory about 3,500) and at least --min-percent % of pixels
# that differ from its background (the demo: 2.3 %).
#
# Usage: scripts/check_report_3d.sh REPORT_DIR OUT.png [--header 64] [--min-colours 64]
#        [--min-percent 0.5] [--size 1000,700]
# Exit 0: drawn; 1: blank or no page; 2: cannot check (no chromium, a chromium
# that gives no WebGL on this machine, bad usage).
# $CHROMIUM overrides the browser.
set -euo pipefail

usage() {
  sed -n '13,17p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
}
(($# >= 2)) || usage
report=$1 out=$2
shift 2
header=64 min_colours=64 min_percent=0.5 size=1000,700
while (($#)); do
  (($# >= 2)) || usage
  case $1 in
    --header) header=$2 ;;
    --min-colours) min_colours=$2 ;;
    --min-percent) min_percent=$2 ;;
    --size) size=$2 ;;
    *) usage ;;
  esac
  shift 2
done

browser=${CHROMIUM:-chromium}
if ! command -v "$browser" >/dev/null; then
  echo "check_report_3d: $browser not found (apt-get install chromium)" >&2
  exit 2
fi
page=$(realpath -m "$report/view3d.html")
if [[ ! -f $page ]]; then
  echo "check_report_3d: FAILED: no $page (the report has no 3D view; see its index.html)" >&2
  exit 1
fi

# A throw-away profile: parallel runs (ctest -j) must not share one, and none is left in $HOME.
profile=$(mktemp -d "${TMPDIR:-/tmp}/check_report_3d.XXXXXX")
trap 'rm -rf "$profile"' EXIT
flags=(
  --headless=new
  # WebGL without a GPU: ANGLE on SwiftShader, which Chromium only uses when told it may.
  --use-gl=angle --use-angle=swiftshader --enable-unsafe-swiftshader
  --user-data-dir="$profile" --no-first-run --no-default-browser-check --disable-extensions
  --hide-scrollbars --window-size="$size" --force-device-scale-factor=1
  # The page renders once its scripts ran; virtual time lets loading finish before the shot.
  --virtual-time-budget=15000 --screenshot="$out"
)
# Chromium's sandbox refuses to run as root (CI).
[[ $(id -u) -ne 0 ]] || flags+=(--no-sandbox)
log="$profile/chromium.log"
as_uri() { /usr/bin/python3 -c 'import pathlib, sys; print(pathlib.Path(sys.argv[1]).as_uri())' "$1"; }

# The canary: a page that only clears a WebGL canvas to pure red. If this
# chromium cannot draw that here (no SwiftShader, a blocked GPU process), the
# machine cannot check a 3D view at all: exit 2, not a failed report.
canary="$profile/canary.html"
cat >"$canary" <<'HTML'
<!doctype html><html><body style="margin:0;background:#fff"><canvas id="c" width="64" height="64"></canvas>
<script>var gl = document.getElementById('c').getContext('webgl', {preserveDrawingBuffer: true});
if (gl) { gl.clearColor(1, 0, 0, 1); gl.clear(gl.COLOR_BUFFER_BIT); }</script></body></html>
HTML
canary_png="$profile/canary.png"
if ! timeout 120 "$browser" "${flags[@]/--screenshot=*/--screenshot=$canary_png}" "$(as_uri "$canary")" >"$log" 2>&1 ||
    ! /usr/bin/python3 -c 'import sys; from PIL import Image; sys.exit(Image.open(sys.argv[1]).convert("RGB").getpixel((32, 32)) != (255, 0, 0))' "$canary_png" 2>/dev/null; then
  tail -n 5 "$log" >&2
  echo "check_report_3d: cannot check: this chromium draws no WebGL canvas here" >&2
  exit 2
fi

rm -f "$out"
url=$(as_uri "$page")
if ! timeout 120 "$browser" "${flags[@]}" "$url" >"$log" 2>&1 || [[ ! -s $out ]]; then
  tail -n 20 "$log" >&2
  echo "check_report_3d: FAILED: chromium wrote no screenshot $out" >&2
  exit 1
fi

/usr/bin/python3 - "$out" "$header" "$min_colours" "$min_percent" <<'EOF'
import sys
from PIL import Image

path, header, min_colours, min_percent = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4])
im = Image.open(path).convert("RGB")
w, h = im.size
canvas = im.crop((0, header, w, h))
counts = canvas.getcolors(maxcolors=canvas.width * canvas.height)
_, background = max(counts)
# Within 8 levels of the background is background: edge blending and rounding, not drawing.
drawn = sum(n for n, c in counts if max(abs(a - b) for a, b in zip(c, background)) > 8)
percent = 100.0 * drawn / (canvas.width * canvas.height)
ok = len(counts) >= min_colours and percent >= min_percent
print(f"check_report_3d: {'ok' if ok else 'FAILED: blank canvas'}: {len(counts)} colours "
      f"(need {min_colours}), {percent:.2f} % drawn (need {min_percent}) in the {canvas.width}x{canvas.height} "
      f"canvas of {path}", file=sys.stdout if ok else sys.stderr)
sys.exit(0 if ok else 1)
EOF
