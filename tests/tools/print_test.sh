#!/usr/bin/env bash
# `sketch mesh --print` for a real printer: the almond at the size it was drawn, on a flat
# base, as STL and 3MF; admesh finds nothing to fix (one part, no disconnected, degenerate
# or reversed facets) and measures its size; PrusaSlicer's command line slices both files
# to G-code with exit 0 and no error; a minimum wall the outline cannot meet exits 4 and
# says where.
#   print_test.sh SKETCH SOURCE_DIR OUT_DIR
set -euo pipefail
sketch="$1" src="$2" out="$3"
for tool in admesh prusa-slicer; do
  if ! command -v "$tool" >/dev/null; then
    if [[ "${SKETCH_REQUIRE_LIVE:-0}" == 1 ]]; then echo "$tool missing (deps/debian-packages.txt)" >&2; exit 1; fi
    echo "SKIP: $tool not installed"; exit 0
  fi
done
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAIL $*"; exit 1; }
almond="$src/examples/almond.jsonl"
"$sketch" mesh "$almond" -o "$out/almond.stl" --print --sls 2 | tee "$out/stl.txt"
"$sketch" mesh "$almond" -o "$out/almond.3mf" --print --sls 2 >"$out/3mf.txt"
grep -q "closed manifold" "$out/stl.txt" || fail "not a closed manifold"
grep -q "no wall thinner than 1.2 mm" "$out/stl.txt" || fail "the wall check did not pass or did not say so"
# The size sketch mesh reports (as drawn on the tablet), and the base.
read -r sx sy sz < <(sed -nE 's/.*; ([0-9.]+) × ([0-9.]+) × ([0-9.]+) mm, as drawn.*/\1 \2 \3/p' "$out/stl.txt")
[[ -n "${sx:-}" ]] || fail "no drawn size in the summary"

admesh "$out/almond.stl" >"$out/admesh.txt"
cat "$out/admesh.txt"
value() { sed -nE "s/^$1 *: *([-0-9.]+).*/\1/p" "$out/admesh.txt" | head -1; }
[[ "$(value 'Number of parts')" == 1 ]] || fail "admesh: not one part"
for stat in 'Degenerate facets' 'Edges fixed' 'Facets removed' 'Facets added' 'Facets reversed' 'Backwards edges' 'Normals fixed'; do
  [[ "$(value "$stat")" == 0 ]] || fail "admesh: $stat is $(value "$stat")"
done
grep -qE 'Total disconnected facets +: +0 +0' "$out/admesh.txt" || fail "admesh: disconnected facets"
# admesh's extent is the drawn size (to the 0.1 mm the summary prints), and it stands on
# the 2 mm base: its lowest point is the base's underside.
python3 - "$out/admesh.txt" "$sx" "$sy" <<'PY' || fail "admesh's size is not the drawn size"
import re, sys
t = open(sys.argv[1]).read()
g = lambda k: float(re.search(rf"{k} = +([-0-9.]+)", t).group(1))
dx, dy = g("Max X") - g("Min X"), g("Max Y") - g("Min Y")
want_x, want_y = float(sys.argv[2]), float(sys.argv[3])
print(f"admesh: {dx:.2f} x {dy:.2f} mm, z from {g('Min Z'):.3f}; summary {want_x} x {want_y} mm")
assert abs(dx - want_x) <= 0.06 and abs(dy - want_y) <= 0.06, "extent"
assert abs(g("Min Z") + 2.0) <= 1e-3, "the base"
PY

# The 3MF says millimetres, and its vertices span the drawn size.
python3 - "$out/almond.3mf" "$sx" <<'PY' || fail "the 3MF is not in millimetres at the drawn size"
import re, sys, zipfile
xml = zipfile.ZipFile(sys.argv[1]).read("3D/3dmodel.model").decode()
assert 'unit="millimeter"' in xml, "unit"
xs = [float(v) for v in re.findall(r'<vertex x="([-0-9.e]+)"', xml)]
print(f"3MF: millimetres, {len(xs)} vertices, x extent {max(xs) - min(xs):.2f} mm")
assert abs(max(xs) - min(xs) - float(sys.argv[2])) <= 0.06, "extent"
PY
for f in almond.stl almond.3mf; do
  timeout 600 prusa-slicer --export-gcode "$out/$f" -o "$out/$f.gcode" >"$out/$f.slicer.txt" 2>&1 || { cat "$out/$f.slicer.txt"; fail "PrusaSlicer could not slice $f"; }
  ! grep -iE '\berror\b' "$out/$f.slicer.txt" || fail "PrusaSlicer reported an error for $f"
  [[ $(grep -c '^G1 ' "$out/$f.gcode") -gt 1000 ]] || fail "$f: hardly any G-code"
  echo "ok   PrusaSlicer sliced $f: $(grep -c '^G1 ' "$out/$f.gcode") moves"
done

set +e
"$sketch" mesh "$almond" -o "$out/thin.stl" --print --sls 2 --min-wall 30 >"$out/thin.txt" 2>&1
rc=$?
set -e
cat "$out/thin.txt"
[[ $rc == 4 ]] || fail "a wall thinner than asked exits 4 (got $rc)"
grep -q "narrower than 30 mm; the narrowest" "$out/thin.txt" || fail "the message does not say where"
echo "all checks passed"
