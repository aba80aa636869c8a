#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Writes what the front ends' shared layer produces, for a before/after comparison of a change
# that must not change behaviour (issue 30 moved the scene builder and the eval outputs from
# app/cli/ to app/common/):
#   tests/tools/frontend_outputs.sh BUILD OUT     then  diff OUT_before/SHA256SUMS OUT_after/SHA256SUMS
# `gics render` (heatmaps on two shapes, field + isolines, scalars, plot SVG), `gics figure`,
# `gics eval` (its CSV curves and summary.json without the seconds it took), gics.render() and
# gics.dataset eval (one worker), all on the bundled meshes, with no descriptor cache.
set -euo pipefail
build=$(realpath "$1")
out=$(realpath -m "$2")
root=$(cd "$(dirname "$0")/../.." && pwd)
gics="$build/app/gics"
spot="$root/resources/meshes/spot.obj"
bob="$root/resources/meshes/bob.obj"
rm -rf "$out"
mkdir -p "$out"
cd "$out"
export GICS_CACHE_DIR="$out/cache"

"$gics" render "$spot" "$bob" -s v:1000 --no-cache --size 640x360 --plot-svg render_pair.svg \
  -o render_pair.png 2>/dev/null
"$gics" render "$spot" -s v:1000 --show field,isolines,wireframe -m exact --size 480x360 \
  -o render_field.png 2>/dev/null
"$gics" geodesic "$spot" -s v:10 -m heat -o scalar.npy 2>/dev/null
"$gics" render "$spot" --scalar scalar.npy --colormap magma --size 320x240 -o render_scalar.png \
  2>/dev/null
"$gics" figure "$spot" "$bob" -s f:100:0.2,0.3 --no-cache --width-mm 120 --dpi 150 \
  --plot-svg figure.svg -o figure.png 2>/dev/null
"$gics" eval --reference "$spot" --shapes "$spot" -d gics:x4 -d wks --queries 40 --out eval_cli \
  --cache-dir "$out/cache" 2>/dev/null
PYTHONPATH="$build/python" /usr/bin/python3 - "$spot" "$bob" <<'EOF'
import sys
import numpy as np
import gics
spot, bob = (gics.read_mesh(p) for p in sys.argv[1:3])
np.save("python_render_pair.npy", gics.render([spot, bob], 1000, method="heat", cache_dir=None,
                                              size=(640, 360)))
np.save("python_render_field.npy", gics.render(spot, 1000, show=["field", "isolines"],
                                               size=(480, 360)))
EOF
PYTHONPATH="$build/python" /usr/bin/python3 -m gics.dataset eval --reference "$spot" \
  --shapes "$spot" -d gics:x4 --queries 40 --workers 1 -o eval_dataset >/dev/null 2>&1

# summary.json records the seconds each part took and the meshes' paths: everything else must
# be equal.
for summary in eval_cli/summary.json eval_dataset/summary.json; do
  /usr/bin/python3 - "$summary" "$root" <<'EOF'
import json, sys
def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in v.items() if "seconds" not in k and "time" not in k and k != "dataset"}
    if isinstance(v, list):
        return [strip(x) for x in v]
    if isinstance(v, str):
        return v.replace(sys.argv[2], "<checkout>")  # the meshes' paths name the checkout
    return v
path = sys.argv[1]
json.dump(strip(json.load(open(path))), open(path + ".stripped", "w"), indent=1, sort_keys=True)
EOF
done
find . -path ./cache -prune -o -type f ! -name summary.json ! -name SHA256SUMS -print | grep -v '/\.blocks/' | sort |
  xargs sha256sum > SHA256SUMS
wc -l < SHA256SUMS
