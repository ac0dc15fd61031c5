#!/usr/bin/env bash
# The main job, no tablet needed: sketchd replays a bundled trace (an XP-Pen Deco 01's HID
# reports of the almond drawing) on a private socket, `sketch run` receives the stream as
# a client, builds the model and writes out/model.obj and out/model.stl, and the viewer
# renders out/model.png headless. With a tablet attached: --live models what is drawn
# (it stops once the pen has rested for 5 s).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
live=0
[[ "${1:-}" == "--live" ]] && live=1
ms() { date +%s%3N; }
t0=$(ms)
./scripts/install-deps.sh
cmake --preset release -DSKETCH_BUILD_TESTS=ON -DSKETCH_BUILD_BENCH=ON >/dev/null
cmake --build --preset release --target sketch_cli sketchd sketch_viewer
t1=$(ms)
bin=build/release
mkdir -p out
run="$(mktemp -d)"
trap 'rm -rf "$run"' EXIT
sock="$run/samples.sock"
if ((live)); then
  "$bin/daemon/sketchd" --socket "$sock" &
  echo "run-example: sketchd is reading your tablet; draw the outline, then shade inside it (stops 5 s after you rest the pen)"
  "$bin/tools/sketch" run --socket "$sock" --out out --until-idle 5 --ic 0.6
  kill -TERM %1 2>/dev/null || true
else
  trace=examples/almond.hid.txt
  "$bin/daemon/sketchd" --socket "$sock" --replay "$trace" --speed 8 --wait-clients 1 --exit-when-done &
  echo "run-example: sketchd replays $trace (XP-Pen Deco 01 reports) at 8x on $sock"
  "$bin/tools/sketch" run --socket "$sock" --out out --ic 0.6
fi
wait || true
t2=$(ms)
xvfb=()
[[ -z "${DISPLAY:-}" ]] && xvfb=(xvfb-run -a -s "-screen 0 1600x1200x24")
"${xvfb[@]}" "$bin/viewer/sketch-viewer" --render out/session.jsonl --screenshot out/model.png --size 1200x450 \
  --layout both --material wood --ic 0.6
t3=$(ms)
echo "run-example: build $((t1 - t0)) ms, sketchd → socket → model $((t2 - t1)) ms, render $((t3 - t2)) ms"
echo "run-example: wrote $(pwd)/out/model.obj, $(pwd)/out/model.stl and $(pwd)/out/model.png"
