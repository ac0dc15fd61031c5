#!/usr/bin/env python3
"""The real viewer window under Xvfb, driven as a person would with synthesized mouse and
keys (xdotool): draw an outline, TAB, shade, drag the IC slider, undo and redo with keys
and with the buttons, save, export, screenshot, New, Escape. The viewer keeps a JSON map
of its widgets and state up to date (--ui-map), which says where to click and what
happened. The saved drawing, rebuilt by `sketch mesh` with the viewer's parameters, must
give the model the window showed (the same number of triangles), the GLB must pass the
Khronos validator (when tests/npm is installed), and the screenshot must show the ink in
the pad and the model in the model view.

    window_test.py VIEWER SKETCH SOURCE_DIR OUT_DIR
"""
import math
import os
import re
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, finish  # noqa: E402
from xdisplay import Pointer, read_png, read_ui_map, require_tools, start_xvfb  # noqa: E402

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
app = subprocess.Popen([viewer, "--no-pen", "--size", "1500x900", "--sls", "4", "--tec", "4", "--save-dir", saves,
                        "--ui-map", ui_path], env=env, stdout=open(os.path.join(out, "viewer.log"), "w"),
                       stderr=subprocess.STDOUT)


def ui():
    return read_ui_map(ui_path)


def wait_for(pred, what, timeout=120):
    """Polls the UI map until pred(map) holds; a failure names what did not happen."""
    end = time.time() + timeout
    m = None
    while time.time() < end:
        if app.poll() is not None:
            break
        m = ui()
        if m and pred(m):
            return m
        time.sleep(0.1)
    check(False, f"{what} (last state: {m and {k: m[k] for k in ('phase', 'strokes', 'triangles', 'ic', 'building')}})")
    return m


def click(rect, fx=0.5, fy=0.5):
    x, y, w, h = rect
    xdo("mousemove", round(x + fx * w), round(y + fy * h), "click", 1)


def settled(m):
    return not m["building"]


try:
    m = wait_for(lambda m: "canvas" in m, "the window opens and maps its widgets", 60)
    if m is None:
        raise RuntimeError("the viewer did not start")
    check(m["phase"] == "outline" and m["strokes"] == 0 and m["triangles"] == 0, "it opens empty, in the outline step")
    cx, cy, cw, ch = m["canvas"]
    # The outline: an ellipse in the middle of the canvas, closed where it started.
    ox, oy, rx, ry = cx + cw / 2, cy + ch / 2, 0.30 * cw, 0.34 * ch
    stroke([(ox + rx * math.cos(2 * math.pi * i / 150), oy + ry * math.sin(2 * math.pi * i / 150)) for i in range(151)])
    m = wait_for(lambda m: m["strokes"] == 1 and m["triangles"] > 0 and settled(m), "the outline becomes a model")
    outline_triangles = m["triangles"]

    xdo("key", "Tab")
    m = wait_for(lambda m: m["phase"] == "shade", "TAB switches to shading")
    # Three shading strokes across the middle: the model follows them.
    for k in range(3):
        yy = oy + (k - 1) * 0.25 * ry
        stroke([(ox - 0.6 * rx + 1.2 * rx * i / 40, yy) for i in range(41)])
    m = wait_for(lambda m: m["strokes"] == 4 and settled(m), "three shading strokes are taken")

    # The IC slider: a click at a fifth of its width sets IC to about a fifth of its range
    # (0 to 1.5). ImGui maps the mouse over the width less the grab and the frame padding
    # (~20 px of ~300), so the value is within (20 / width) · 1.5 of the linear guess.
    x, y, sw, sh = m["ic_slider"]
    click(m["ic_slider"], 0.2)
    m = wait_for(lambda m: abs(m["ic"] - 0.6) > 1e-6 and settled(m), "the IC slider moves")
    check(abs(m["ic"] - 0.2 * 1.5) <= 20 / sw * 1.5 + 0.02, f"IC follows the click: {m['ic']:.3f} vs 0.30")
    ic = m["ic"]

    # Undo and redo: keys, then the panel's buttons.
    xdo("key", "ctrl+z")
    m = wait_for(lambda m: m["strokes"] == 3 and settled(m), "Ctrl+Z undoes the last stroke")
    xdo("key", "ctrl+y")
    m = wait_for(lambda m: m["strokes"] == 4 and settled(m), "Ctrl+Y redoes it")
    click(m["undo"])
    m = wait_for(lambda m: m["strokes"] == 3 and settled(m), "the Undo button undoes")
    click(m["redo"])
    m = wait_for(lambda m: m["strokes"] == 4 and settled(m), "the Redo button redoes")
    triangles = m["triangles"]

    # Save, export, screenshot (the model view must have the pointer off the widgets).
    xdo("mousemove", round(ox), round(oy))
    for key in ("s", "e", "F12"):
        xdo("key", key)
    deadline = time.time() + 60
    want = {"jsonl": None, "glb": None, "png": None}
    while time.time() < deadline and None in want.values():
        for f in os.listdir(saves):
            for ext in want:
                if f.endswith("." + ext) and not f.endswith(".tmp"):
                    want[ext] = os.path.join(saves, f)
        time.sleep(0.2)
    check(None not in want.values(), f"S, E and F12 write the drawing, the model and a screenshot: {want}")

    if want["jsonl"]:
        # The same drawing, rebuilt offline with the viewer's parameters: the same model.
        r = subprocess.run([sketch, "mesh", want["jsonl"], "-o", os.path.join(out, "rebuilt.obj"), "--sls", "4",
                            "--tec", "4", "--ic", repr(ic)], capture_output=True, text=True)
        got = re.search(r"(\d+) faces", r.stdout)
        check(r.returncode == 0 and got is not None, f"sketch mesh rebuilds the saved drawing: {r.stdout}{r.stderr}")
        if got:
            check(int(got.group(1)) == triangles,
                  f"the window showed the model sketch mesh builds: {triangles} vs {got.group(1)} triangles")
    validator = os.path.join(src, "tests/npm/validate-gltf.mjs")
    if want["glb"] and os.path.isdir(os.path.join(src, "tests/npm/node_modules/gltf-validator")):
        r = subprocess.run(["node", validator, want["glb"]], capture_output=True, text=True)
        check(r.returncode == 0, f"the exported GLB passes the Khronos validator: {r.stdout}{r.stderr}")
    if want["png"]:
        w, h, bpp, rows = read_png(want["png"])
        check((w, h) == (1500, 900), f"the screenshot is the window's size: {w}x{h}")

        def count(rect, pred):
            x0, y0, rw, rh = rect
            return sum(pred(rows[y][x * bpp:x * bpp + 3]) for y in range(y0, y0 + rh, 2) for x in range(x0, x0 + rw, 2))
        ink = count(m["canvas"], lambda p: max(p) < 90)
        # The model: clay is neither the background's near-white nor grey; its silhouette
        # covers much of the ellipse's area at the framing scale (loosely: a tenth of it).
        model = count(m["model"], lambda p: p[0] - p[2] > 25)
        ellipse = math.pi * rx * ry / 4  # sampled every other pixel
        check(ink > 2 * math.pi * math.sqrt((rx * rx + ry * ry) / 2) / 4, f"the pad shows the ink ({ink} samples)")
        check(model > 0.1 * ellipse, f"the model view shows the model ({model} samples vs ellipse {ellipse:.0f})")

    check(m.get("take_home") == "" and not any(f.startswith("visit-") for f in os.listdir(saves)),
          "without --take-home nothing is saved for a phone and no code is shown")
    click(m["new"])
    m = wait_for(lambda m: m["strokes"] == 0 and m["triangles"] == 0 and m["phase"] == "outline",
                 "New starts over")
    xdo("key", "Escape")
    try:
        rc = app.wait(timeout=20)
        check(rc == 0, f"Escape quits cleanly (exit {rc})")
    except subprocess.TimeoutExpired:
        check(False, "Escape quits within 20 s")
except Exception as e:  # a check that could not go on: a failure, never a pass
    check(False, f"the test stopped: {e!r}")
finally:
    if app.poll() is None:
        app.kill()
    xvfb.terminate()  # not SIGKILL: Xvfb removes its lock and socket for the next one
    xvfb.wait()
    print(open(os.path.join(out, "viewer.log")).read()[-2000:])

finish()
