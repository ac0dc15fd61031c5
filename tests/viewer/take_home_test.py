#!/usr/bin/env python3
"""The kiosk's "take it home", end to end with real parts: `sketch serve` on the models
folder; the kiosk window under Xvfb, where a visitor draws an outline and shades it with
the mouse (xdotool); once they leave it alone the model is saved into the folder and its
QR code shown; a screenshot of the window; zbarimg reads the code off it; headless
Chromium opens that URL from `sketch serve` and the model loads (<model-viewer>'s load
event, and model pixels in Chromium's screenshot). A further stroke saves the model again
under the same name (the code stays good); the idle reset clears the screen and the code,
not the saved model.

    take_home_test.py VIEWER SKETCH SOURCE_DIR OUT_DIR
"""
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, finish  # noqa: E402
from xdisplay import Pointer, read_png, read_ui_map, require_tools, required, start_xvfb  # noqa: E402

viewer, sketch, src, out = sys.argv[1:5]
require_tools("Xvfb", "xdotool", "zbarimg", "chromium")

shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
models = os.path.join(out, "models")
shots = os.path.join(out, "shots")
os.makedirs(models)
os.makedirs(shots)

server = subprocess.Popen([sketch, "serve", models, "--listen", "127.0.0.1:0"], stdout=subprocess.PIPE,
                          stderr=open(os.path.join(out, "serve.log"), "w"), text=True)
banner = server.stdout.readline()
port = int(re.search(r":(\d+)/", banner).group(1))
base_url = f"http://127.0.0.1:{port}"

xvfb, env = start_xvfb(out, "1920x1080x24")
pointer = Pointer(env)
xdo, stroke = pointer.xdo, pointer.stroke
ui_path = os.path.join(out, "ui.json")
IDLE_RESET = 60  # more than the checks between two touches take on a busy machine
app = subprocess.Popen([viewer, "--kiosk", "--no-pen", "--sls", "4", "--tec", "4", "--save-dir", shots, "--ui-map", ui_path,
                        "--take-home", models, "--take-home-url", base_url, "--take-home-after", "1.5",
                        "--idle-reset", str(IDLE_RESET), "--attract", os.path.join(src, "examples/almond.jsonl")],
                       env=env, stdout=open(os.path.join(out, "viewer.log"), "w"), stderr=subprocess.STDOUT)


def ui():
    return read_ui_map(ui_path)


def wait_for(pred, what, timeout=120):
    end = time.time() + timeout
    m = None
    while time.time() < end and app.poll() is None:
        m = ui()
        if m and pred(m):
            return m
        time.sleep(0.1)
    check(False, f"{what} (last state: {m and {k: m.get(k) for k in ('phase', 'strokes', 'triangles', 'building', 'take_home')}})")
    raise RuntimeError(what)


def click(rect):
    x, y, w, h = rect
    xdo("mousemove", round(x + w / 2), round(y + h / 2), "click", 1)


def newest_screenshot(after):
    end = time.time() + 30
    while time.time() < end:
        for f in sorted(os.listdir(shots)):
            p = os.path.join(shots, f)
            if f.startswith("screenshot-") and f.endswith(".png") and os.path.getmtime(p) >= after:
                time.sleep(0.3)  # written whole (the viewer writes it in one go)
                return p
        time.sleep(0.2)
    return None


# Chromium through the DevTools protocol, waiting in real time for the model (a textured
# GLB's decoding does not advance --dump-dom's virtual time).
page_loads = os.path.join(src, "tests/support/page_loads.py")
if subprocess.run(["/usr/bin/python3", "-c", "import websockets"], capture_output=True).returncode != 0:
    if required():
        sys.exit("python3-websockets is missing (deps/debian-packages.txt)")
    print("SKIP: python3-websockets not installed")
    sys.exit(0)

try:
    m = wait_for(lambda m: "canvas" in m and m["canvas_size"][2:] == m["pad"][2:], "the kiosk opens", 60)
    check(m["take_home"] == "", "no code before anyone drew")
    # The paper at the screen's resolution: the canvas is the pad, a pixel for a pixel.
    check(m["canvas"] == m["pad"] and m["canvas_size"][2:] == m["pad"][2:],
          f"the paper fills the pad, one canvas pixel per screen pixel: canvas {m['canvas']} of "
          f"{m['canvas_size'][2:]} in the pad {m['pad']}")
    kiosk_canvas = m["canvas_size"][2:]
    cx, cy, cw, ch = m["canvas"]
    ox, oy, rx, ry = cx + cw / 2, cy + ch / 2, 0.32 * cw, 0.30 * ch
    # A visitor: an outline, then SHADE and two strokes across it.
    stroke([(ox + rx * math.cos(2 * math.pi * i / 120), oy + ry * math.sin(2 * math.pi * i / 120)) for i in range(121)])
    m = wait_for(lambda m: m["strokes"] == 1 and m["triangles"] > 0 and not m["building"], "the outline becomes a model")
    click(m["shade"])
    m = wait_for(lambda m: m["phase"] == "shade", "SHADE")
    for k in (-1, 1):
        stroke([(ox - 0.7 * rx + 1.4 * rx * i / 40, oy + k * 0.3 * ry) for i in range(41)])
    t_drawn = time.time()
    m = wait_for(lambda m: m["strokes"] == 3 and not m["building"], "the shading strokes are taken", 60)
    m = wait_for(lambda m: m["take_home"] != "", "left alone, the model is saved and its code shown", 60)
    check(m["strokes"] == 3, f"the visitor's drawing ({m['strokes']} strokes)")
    url = m["take_home"]
    check(time.time() - t_drawn >= 1.5, f"not before the visitor left it alone 1.5 s ({time.time() - t_drawn:.1f} s)")
    name = url.rsplit("/", 1)[-1]
    check(url == f"{base_url}/m/{name}" and re.fullmatch(r"visit-\d{8}-\d{6}-\d+", name) is not None, f"its page's URL: {url}")
    check("qr" in m, "the code is on the screen (the widget map has it)")

    # The screenshot, and the code read back off it by zbar.
    xdo("mousemove", 5, 5)
    t0 = time.time() - 1
    xdo("key", "F12")
    shot = newest_screenshot(t0)
    check(shot is not None, "F12 writes a screenshot")
    decoded = subprocess.run(["zbarimg", "--raw", "-q", "-Sdisable", "-Sqrcode.enable", shot], capture_output=True,
                             text=True).stdout.strip()
    check(decoded == url, f"zbarimg reads the code off the screenshot: {decoded!r}")

    # What was saved: whole files only, the record last.
    files = sorted(os.listdir(models))
    check(all(os.path.exists(os.path.join(models, name + ext)) for ext in (".glb", ".png", ".session.jsonl", ".json")),
          f"the GLB, its poster, the drawing and the record are in the folder: {files}")
    check(not any(f.endswith(".tmp") for f in files), "no temporary file is left")
    record = json.load(open(os.path.join(models, name + ".json")))
    check(record.get("ok") is True and record.get("closed") is True and record.get("triangles", 0) > 0,
          f"the record: a closed model ({record.get('triangles')} triangles)")
    check(os.path.getsize(os.path.join(models, name + ".glb")) <= 3_000_000, "the phone's GLB is within its 3 MB budget")
    # A further stroke: saved again under the same name, so the code stays good. (Before
    # the slow checks below: the idle reset must not come first, however loaded the
    # machine.)
    before = os.path.getmtime(os.path.join(models, name + ".json"))
    time.sleep(1.1)
    stroke([(ox - 0.5 * rx + rx * i / 30, oy) for i in range(31)])
    m = wait_for(lambda m: m["strokes"] == 4 and not m["building"], "the fourth stroke is taken")
    end = time.time() + 60
    while time.time() < end and os.path.getmtime(os.path.join(models, name + ".json")) <= before:
        time.sleep(0.2)
    check(os.path.getmtime(os.path.join(models, name + ".json")) > before, "the changed model is saved again")
    m = ui()
    check(m["take_home"] == url, "under the same name: the code does not change")
    check(len([f for f in os.listdir(models) if f.endswith(".json")]) == 1, "one model per visitor")

    validator = os.path.join(src, "tests/npm/validate-gltf.mjs")
    if os.path.isdir(os.path.join(src, "tests/npm/node_modules/gltf-validator")):
        r = subprocess.run(["node", validator, os.path.join(models, name + ".glb")], capture_output=True, text=True)
        check(r.returncode == 0, f"the GLB passes the Khronos validator: {r.stdout.strip()}{r.stderr.strip()}")
    session = subprocess.run([sketch, "mesh", os.path.join(models, name + ".session.jsonl"), "-o",
                              os.path.join(out, "rebuilt.obj"), "--sls", "4", "--tec", "4"], capture_output=True, text=True)
    check(session.returncode == 0, f"the saved drawing rebuilds with sketch mesh: {session.stdout.strip()[-200:]}")
    # It records the paper's size, so a reader with another canvas keeps its proportions:
    # the same outline's extent, width over height, at the kiosk's canvas and at 1024x768
    # (a stretch would change it by (1024/768)/(w/h), 1.9 times for a 726x1026 pad), to
    # two grid cells of 4 px over the smaller model's ~350 px: 5 %.
    pad = [json.loads(l) for l in open(os.path.join(models, name + ".session.jsonl")) if '"device"' in l and '"x_max"' in l]
    check(pad and [pad[0].get("x_max"), pad[0].get("y_max")] == kiosk_canvas,
          f"the drawing records the paper's size: {pad[:1]} against {kiosk_canvas}")

    def extent(canvas):
        obj = os.path.join(out, f"rebuilt-{canvas}.obj")
        subprocess.run([sketch, "mesh", os.path.join(models, name + ".session.jsonl"), "-o", obj, "--sls", "4", "--tec", "4",
                        "--canvas", canvas], capture_output=True, text=True)
        xs, ys = [], []
        for line in open(obj):
            if line.startswith("v "):
                _, x, y, _ = line.split()
                xs.append(float(x)), ys.append(float(y))
        return (max(xs) - min(xs)) / (max(ys) - min(ys))
    native_aspect, fixed_aspect = extent(f"{kiosk_canvas[0]}x{kiosk_canvas[1]}"), extent("1024x768")
    check(abs(native_aspect / fixed_aspect - 1) < 0.05,
          f"the outline keeps its proportions on another canvas: {native_aspect:.3f} on the paper, {fixed_aspect:.3f} at 1024x768")

    # The phone: Chromium opens what the code says, from sketch serve.
    page_png = os.path.join(out, "phone.png")
    loads = subprocess.run(["/usr/bin/python3", page_loads, decoded or url, "--screenshot", page_png, "--timeout", "180"],
                           capture_output=True, text=True, timeout=300)
    print(f"page: {loads.stdout.strip()} {loads.stderr.strip()[-300:]}")
    check(loads.returncode == 0 and f'"model": "{name}"' in loads.stdout, "the model's page loads the model in Chromium")
    if os.path.exists(page_png):
        w, h, bpp, rows = read_png(page_png)
        # Clay (warm: red well above blue) in the model-viewer's part of the page.
        clay = sum(1 for y in range(130, min(h, 640), 3) for x in range(40, w - 40, 3)
                   if rows[y][x * bpp] - rows[y][x * bpp + 2] > 25)
        check(clay > 500, f"the model's pixels are on the page ({clay} samples of clay)")
    else:
        check(False, "Chromium writes a screenshot of the page")

    # The visitor walks away: the idle reset clears the screen and the code, not the model.
    m = wait_for(lambda m: m["strokes"] == 0 or m["take_home"] == "", "the idle reset comes", IDLE_RESET + 60)
    m = wait_for(lambda m: m["take_home"] == "", "the code goes with the drawing", 10)
    check(os.path.exists(os.path.join(models, name + ".glb")) and os.path.exists(os.path.join(models, name + ".json")),
          "the saved model stays for the visitor's phone")
    r = subprocess.run(["/usr/bin/python3", page_loads, url, "--timeout", "180"], capture_output=True, text=True, timeout=300)
    check(r.returncode == 0, f"and its page still loads: {r.stdout.strip()}")
except Exception as e:  # a check that could not go on: a failure, never a pass
    check(False, f"the test stopped: {e!r}")
finally:
    if app.poll() is None:
        app.kill()
    server.terminate()
    xvfb.terminate()
    xvfb.wait()
    print(open(os.path.join(out, "viewer.log")).read()[-2000:])

finish()
