#!/usr/bin/env python3
"""The shading detail survives a byte budget: the fish (its scales shaded in) built whole,
and within 3 MB with and without the normal maps that carry the full mesh's relief; all
three rendered by <model-viewer> in headless Chromium from the same fixed camera (two
views), and the budgeted renders compared with the full one over the model's pixels:
SSIM of the luminance ≥ 0.9 with the maps, and nearer the full model with them than
without (SSIM and mean luminance error). The files pass the Khronos validator. And a
budget is always met with a closed mesh while any fits: 300 kB and 100 kB.

    normal_map_test.py SKETCH SOURCE_DIR OUT_DIR
"""
import json
import os
import re
import shutil
import struct
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, finish  # noqa: E402

sketch, src, out = sys.argv[1:4]
require = os.environ.get("SKETCH_REQUIRE_NPM") == "1"
have = shutil.which("chromium") and os.path.isdir(os.path.join(src, "tests/npm/node_modules/@google/model-viewer")) and \
    subprocess.run(["/usr/bin/python3", "-c", "import numpy, websockets"], capture_output=True).returncode == 0
if not have:
    if require:
        sys.exit("chromium, tests/npm or python3-numpy/python3-websockets missing")
    print("SKIP: chromium, tests/npm or python3-numpy/python3-websockets missing")
    sys.exit(0)

shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
fish = os.path.join(src, "examples/fish.jsonl")


def mesh(name, *args):
    r = subprocess.run([sketch, "mesh", fish, "-o", os.path.join(out, name), *args], capture_output=True, text=True)
    print(r.stdout.splitlines()[0] if r.stdout else r.stderr.strip())
    return r


def glb_json(path):
    d = open(path, "rb").read()
    n = struct.unpack("<I", d[12:16])[0]
    return json.loads(d[20:20 + n])


mesh("full.glb")
budget = 3_000_000
r = mesh("mapped.glb", "--max-bytes", str(budget))
check(r.returncode == 0 and os.path.getsize(os.path.join(out, "mapped.glb")) <= budget, "within 3 MB with normal maps")
r = mesh("flat.glb", "--max-bytes", str(budget), "--no-normal-map")
check(r.returncode == 0 and os.path.getsize(os.path.join(out, "flat.glb")) <= budget, "within 3 MB without")
j = glb_json(os.path.join(out, "mapped.glb"))
check(all("normalTexture" in m for m in j["materials"]) and
      all("TANGENT" in p["attributes"] for p in j["meshes"][0]["primitives"]), "the budgeted GLB has normal maps and tangents")
check(not any("normalTexture" in m for m in glb_json(os.path.join(out, "flat.glb"))["materials"]), "--no-normal-map has none")
for name in ("mapped.glb", "flat.glb"):
    v = subprocess.run(["node", os.path.join(src, "tests/npm/validate-gltf.mjs"), os.path.join(out, name)], capture_output=True, text=True)
    check(v.returncode == 0, f"{name}: the Khronos validator, warnings included: {v.stdout.strip()}{v.stderr.strip()}")

# Every budget a closed mesh fits is met (coarser geometry when simplification alone cannot).
for small in (300_000, 100_000):
    r = mesh(f"small-{small}.glb", "--max-bytes", str(small))
    path = os.path.join(out, f"small-{small}.glb")
    check(r.returncode == 0 and os.path.getsize(path) <= small and "closed manifold" in r.stdout,
          f"{small} bytes: a closed model within it ({os.path.getsize(path) if os.path.exists(path) else 0} bytes)")

# The same camera for all three: the full model's bounding box centre, a fixed distance.
j = glb_json(os.path.join(out, "full.glb"))
acc = j["accessors"][j["meshes"][0]["primitives"][0]["attributes"]["POSITION"]]
node = j["nodes"][0]
scale, move = node.get("scale", [1, 1, 1]), node.get("translation", [0, 0, 0])
lo = [acc["min"][k] * scale[k] + move[k] for k in range(3)]
hi = [acc["max"][k] * scale[k] + move[k] for k in range(3)]
target = "%20".join(f"{(lo[k] + hi[k]) / 2:.5f}m" for k in range(3))
radius = 2.1 * max(hi[k] - lo[k] for k in range(3))
shutil.copy(os.path.join(src, "tests/tools/compare.html"), out)
server = subprocess.Popen([sketch, "serve", out, "--listen", "127.0.0.1:0"], stdout=subprocess.PIPE,
                          stderr=open(os.path.join(out, "serve.log"), "w"), text=True)
port = int(re.search(r":(\d+)/", server.stdout.readline()).group(1))
try:
    for view, orbit in (("front", "0deg%2090deg"), ("above", "20deg%2070deg")):
        shots = {}
        for name in ("full", "mapped", "flat"):
            png = os.path.join(out, f"{view}-{name}.png")
            url = f"http://127.0.0.1:{port}/compare.html?m=/{name}.glb&o={orbit}%20{radius:.4f}m&t={target}"
            r = subprocess.run(["/usr/bin/python3", os.path.join(src, "tests/support/page_loads.py"), url, "--screenshot", png,
                                "--size", "800x600", "--timeout", "240"], capture_output=True, text=True, timeout=400)
            check(r.returncode == 0, f"{view}: {name}.glb loads in <model-viewer> ({r.stdout.strip()})")
            shots[name] = png
        score = {}
        for name in ("mapped", "flat"):
            r = subprocess.run(["/usr/bin/python3", os.path.join(src, "tests/support/ssim.py"), shots["full"], shots[name]],
                               capture_output=True, text=True)
            score[name] = [float(x) for x in r.stdout.split()[:3]] if r.returncode == 0 else [0, 0, 99]
            print(f"{view} {name}: SSIM {score[name][0]:.4f} over {int(score[name][1])} pixels, "
                  f"mean luminance error {score[name][2]:.3f}")
        check(score["mapped"][0] >= 0.9, f"{view}: with the maps the shading is the full model's (SSIM {score['mapped'][0]:.4f} ≥ 0.9)")
        check(score["mapped"][0] > score["flat"][0] and score["mapped"][2] < score["flat"][2],
              f"{view}: nearer the full model with the maps than without (SSIM {score['mapped'][0]:.4f} vs "
              f"{score['flat'][0]:.4f}, error {score['mapped'][2]:.3f} vs {score['flat'][2]:.3f})")
finally:
    server.terminate()
finish()
