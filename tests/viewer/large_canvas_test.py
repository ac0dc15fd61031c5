#!/usr/bin/env python3
"""A canvas larger than the live model's (2048 × 1536: twice 1024 × 768 each way, so the
live grid is 2 px against the parameters' 1), in the real window under Xvfb, drawn with
synthesized mouse input. The pen lift shows the model on the live grid, and once the
drawing is still the refine replaces it with the model at SLS 1. Each must be what
`sketch mesh` makes of the saved drawing at its spacing (the same number of triangles),
their ratio what halving the spacing gives a uniform grid (area over spacing², plus the
rim's length over spacing: between 2 and 4, near 4 for a large ellipse), and an export —
one made at once, before the refine, and one after it — has the refined model's triangles.
"""
import json
import math
import os
import re
import shutil
import struct
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, finish  # noqa: E402
from xdisplay import Pointer, read_ui_map, require_tools, start_xvfb  # noqa: E402

viewer, sketch, src, out = sys.argv[1:5]
require_tools("Xvfb", "xdotool")

shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
xvfb, env = start_xvfb(out, "1600x1000x24")
pointer = Pointer(env)
xdo, stroke = pointer.xdo, pointer.stroke
ui_path = os.path.join(out, "ui.json")
saves = os.path.join(out, "saves")
os.makedirs(saves)
CANVAS = "2048x1536"
app = subprocess.Popen([viewer, "--no-pen", "--size", "1500x900", "--canvas", CANVAS, "--save-dir", saves,
                        "--ui-map", ui_path], env=env, stdout=open(os.path.join(out, "viewer.log"), "w"),
                       stderr=subprocess.STDOUT)


def wait_for(pred, what, timeout=240):
    end = time.time() + timeout
    m = None
    while time.time() < end:
        if app.poll() is not None:
            break
        m = read_ui_map(ui_path)
        if m and pred(m):
            return m
        time.sleep(0.05)
    check(False, f"{what} (last state: {m and {k: m.get(k) for k in ('strokes', 'triangles', 'building', 'refining')}})")
    return m


def glb_triangles(path):
    """The triangles of a GLB's meshes: each primitive's index count over 3."""
    data = open(path, "rb").read()
    length, kind = struct.unpack_from("<I4s", data, 12)
    assert kind == b"JSON"
    doc = json.loads(data[20:20 + length])
    return sum(doc["accessors"][p["indices"]]["count"] // 3 for mesh in doc["meshes"] for p in mesh["primitives"])


def newest(ext, seen):
    """A new file of this kind in the save folder (not a temporary one), waited for."""
    end = time.time() + 240
    while time.time() < end:
        for f in sorted(os.listdir(saves)):
            if f.endswith("." + ext) and f not in seen:
                path = os.path.join(saves, f)
                size = os.path.getsize(path)
                time.sleep(0.5)  # written whole (the viewer writes, then closes)
                if os.path.getsize(path) == size:
                    return path
        time.sleep(0.2)
    return None


def rebuilt(drawing, sls):
    r = subprocess.run([sketch, "mesh", drawing, "-o", os.path.join(out, f"rebuilt-{sls}.ply"), "--canvas", CANVAS,
                        "--sls", str(sls), "--tec", str(sls)], capture_output=True, text=True)
    got = re.search(r"(\d+) faces", r.stdout)
    check(r.returncode == 0 and got is not None, f"sketch mesh rebuilds the saved drawing at SLS {sls}: {r.stdout}{r.stderr}")
    return int(got.group(1)) if got else -1


try:
    m = wait_for(lambda m: "canvas" in m, "the window opens", 60)
    if m is None:
        raise RuntimeError("the viewer did not start")
    cx, cy, cw, ch = m["canvas"]
    check(m["canvas_size"][2:] == [2048, 1536], f"the canvas is {CANVAS}: {m['canvas_size']}")
    ox, oy, rx, ry = cx + cw / 2, cy + ch / 2, 0.16 * cw, 0.18 * ch
    stroke([(ox + rx * math.cos(2 * math.pi * i / 150), oy + ry * math.sin(2 * math.pi * i / 150)) for i in range(151)])
    # The lift: the model on the live grid, a refine to come.
    m = wait_for(lambda m: m["strokes"] == 1 and m["triangles"] > 0 and not m["building"], "the outline becomes a model")
    seen = set(os.listdir(saves))
    xdo("mousemove", round(ox), round(oy))
    early = m["refining"]
    coarse = m["triangles"]
    xdo("key", "e")  # at once: before the refine, the export builds at SLS 1 itself
    first_export = newest("glb", seen)
    m = wait_for(lambda m: m["status"].startswith("exported"), "the first export is written")
    check(re.search(r"exported .*\.glb \(\d+ triangles\)$", m["status"]) is not None,
          f"the first export was built at SLS 1 off the UI thread, the refine not there yet: {m['status']!r}")
    m = wait_for(lambda m: not m["refining"] and not m["building"], "the refine comes")
    fine = m["triangles"]
    check(early, "right after the lift a refine is due (the model on screen is on the live grid)")
    xdo("key", "s")
    drawing = newest("jsonl", seen)
    check(drawing is not None, "S saves the drawing")
    if drawing:
        want_coarse, want_fine = rebuilt(drawing, 2), rebuilt(drawing, 1)
        check(coarse == want_coarse, f"the lift's model is the drawing at SLS 2: {coarse} vs {want_coarse} triangles")
        check(fine == want_fine, f"the refined model is the drawing at SLS 1: {fine} vs {want_fine} triangles")
        check(2 < fine / coarse <= 4.2, f"halving the spacing: {fine / coarse:.2f} × the triangles (2 to 4)")
    check(first_export is not None and glb_triangles(first_export) == fine,
          f"the export made before the refine is at SLS 1: {first_export and glb_triangles(first_export)} vs {fine}")
    seen = set(os.listdir(saves))
    xdo("key", "e")
    second_export = newest("glb", seen)
    check(second_export is not None and glb_triangles(second_export) == fine,
          f"the export after the refine is the model on screen: {second_export and glb_triangles(second_export)} vs {fine}")
    xdo("key", "Escape")
    try:
        rc = app.wait(timeout=30)
        check(rc == 0, f"Escape quits cleanly (exit {rc})")
    except subprocess.TimeoutExpired:
        check(False, "Escape quits within 30 s")
except Exception as e:  # a check that could not go on: a failure, never a pass
    check(False, f"the test stopped: {e!r}")
finally:
    if app.poll() is None:
        app.kill()
    xvfb.terminate()
    xvfb.wait()
    print(open(os.path.join(out, "viewer.log")).read()[-2000:])
finish()
