#!/bin/sh
# One-shot `sketch mesh` of the almond (examples/almond.jsonl, its outline and 14 shading
# strokes) on each canvas, every cell meshed and adaptive: the median wall time of RUNS
# whole processes (first-touch page faults and all, as a user runs it), the peak RSS, and
# the triangles. Usage: bench/canvas.sh [BUILD_DIR] [RUNS] [ADAPTIVE_PX]
set -eu
build=${1:-build/release}
runs=${2:-5}
adaptive=${3:-0.3}
src=$(dirname "$0")/..
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf '%-10s %-14s %10s %10s %12s\n' canvas mesh "median s" "peak MB" triangles
for canvas in 1024x768 1920x1080 3840x2160; do
  for a in 0 "$adaptive"; do
    : >"$out/times"
    for _ in $(seq "$runs"); do
      /usr/bin/time -f '%e %M' -o "$out/one" "$build/tools/sketch" mesh "$src/examples/almond.jsonl" -o "$out/m.ply" \
        --canvas "$canvas" --adaptive "$a" >"$out/summary"
      cat "$out/one" >>"$out/times"
    done
    median=$(sort -n "$out/times" | awk '{t[NR]=$1; m[NR]=$2} END {print t[int((NR+1)/2)], m[int((NR+1)/2)]/1024}')
    tris=$(sed -n 's/.* vertices, \([0-9]*\) faces.*/\1/p' "$out/summary" | head -1)
    label=$([ "$a" = 0 ] && echo uniform || echo "adaptive $a")
    printf '%-10s %-14s %10s %10.0f %12s\n' "$canvas" "$label" ${median%% *} ${median##* } "$tris"
  done
done
