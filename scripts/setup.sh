#!/usr/bin/env bash
# One-stop set-up on Debian 12: install the Debian packages hippo needs (only
# when one is missing), configure and build. Idempotent; fails loudly.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libopen3d-dev libembree-dev libtbb-dev libnanoflann-dev
  nlohmann-json3-dev libcli11-dev libpng-dev libjpeg-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-dev pybind11-dev python3-numpy python3-pytest python3-pil
  libjs-three  # the report's 3D view (three.js, copied into each report)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  [[ $(id -u) -eq 0 ]] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

build_type=${HIPPO_BUILD_TYPE:-Release}
cmake -S . -B build -DCMAKE_BUILD_TYPE="$build_type" >/dev/null
log=build/build.log
if ! cmake --build build -j2 >"$log" 2>&1; then
  grep -E -B2 -A6 "error" "$log" | head -n 80 >&2
  echo "setup: build failed, full log in $log" >&2
  exit 1
fi
# Make `import hippo` work for Debian's /usr/bin/python3 without PYTHONPATH:
# a .pth file in the user's site-packages pointing at build/python.
if site=$(/usr/bin/python3 -m site --user-site 2>/dev/null) && mkdir -p "$site" 2>/dev/null; then
  echo "$PWD/build/python" >"$site/hippo.pth" || true
fi
echo "setup: build ready in build/ (Python: /usr/bin/python3 -c 'import hippo')" >&2
