#!/usr/bin/env bash
# Renders the 200 real drawings of tests/data/human-drawings (Quick, Draw!, CC BY 4.0) as
# one contact sheet, docs/drawings.png: each drawing's strokes coloured by what they
# became (docs/mesh.md, "Drawings"), beside its model. Needs build/release.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
xvfb=()
[[ -n "${DISPLAY:-}" ]] || xvfb=(xvfb-run -a -s "-screen 0 1600x1200x24")
"${xvfb[@]}" build/release/viewer/sketch-viewer --sheet tests/data/human-drawings/*.ndjson \
  --screenshot docs/drawings.png --size 200x130 --columns 10 --sls 2 --tec 2
