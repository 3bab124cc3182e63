#!/usr/bin/env bash
# Checks the layering of src/hippo/ (README "Code map"): a file may include
# headers of its own folder and of lower layers only; the stages of one layer
# never include each other. A folder missing from the table fails too, so a
# new folder has to be given its layer here.
# Usage: scripts/check_layers.sh [SRC=src/hippo]   Exit 0: layered; 1: violations listed.
set -euo pipefail
src=${1:-$(dirname "$0")/../src/hippo}
declare -A layer=(
  [util]=0 [types]=1 [io]=2 [geometry]=3
  [segment]=4 [synth]=4 [eval]=4 [dreamer]=4 [track]=4 [update]=4 [report]=4
  [pipeline]=5
  [testing]=6  # fixtures and baselines: hippo_testing, never hippo_core
)
bad=0
for dir in "$src"/*/; do
  from=$(basename "$dir")
  if [[ -z ${layer[$from]+x} ]]; then
    echo "check_layers: $from/ has no layer in scripts/check_layers.sh"
    bad=1
    continue
  fi
  while IFS=: read -r file line text; do
    to=$(sed -E 's/.*#include ["<]hippo\/([^/]+)\/.*/\1/' <<<"$text")
    [[ $to == "$from" ]] && continue
    if [[ -z ${layer[$to]+x} ]]; then
      echo "$file:$line: includes hippo/$to/, a folder with no layer"
      bad=1
    elif ((layer[$to] >= layer[$from])); then
      echo "$file:$line: $from (layer ${layer[$from]}) includes $to (layer ${layer[$to]}): ${text#"${text%%[![:space:]]*}"}"
      bad=1
    fi
  done < <(grep -HnE '#include ["<]hippo/' "$dir"*.h "$dir"*.cpp 2>/dev/null || true)
  if grep -Hn '#include "' "$dir"*.h "$dir"*.cpp 2>/dev/null | grep -v '#include "hippo/'; then
    echo "check_layers: include library headers as \"hippo/<folder>/<file>.h\""
    bad=1
  fi
done
if ((bad)); then
  echo "check_layers: FAILED"
  exit 1
fi
echo "check_layers: $(ls -d "$src"/*/ | wc -l) folders layered"
