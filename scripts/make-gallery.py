#!/usr/bin/env python3
"""Renders the bundled examples into docs/gallery/ and writes docs/gallery.md."""
import json, os, re, subprocess

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
os.chdir(root)
bin_ = "build/release"
gallery = json.load(open("examples/gallery.json"))["examples"]
os.makedirs("docs/gallery", exist_ok=True)
xvfb = [] if os.environ.get("DISPLAY") else ["xvfb-run", "-a", "-s", "-screen 0 1600x1200x24"]
rows = []
for e in gallery:
    name, ic, sls = e["name"], e["ic"], e["sls"]
    extra = ["--thickness", str(e["thickness"])] if "thickness" in e else []
    mesh = subprocess.run([f"{bin_}/tools/sketch", "mesh", f"examples/{name}.jsonl", "-o", f"/tmp/gallery-{name}.off",
                           "--ic", str(ic), "--sls", str(sls), "--tec", str(sls)] + extra,
                          check=True, capture_output=True, text=True).stdout
    method = re.search(r"(sweep|general) method", mesh).group(1)
    tris = re.search(r"(\d+) faces", mesh).group(1)
    png = f"docs/gallery/{name}.png"
    subprocess.run(xvfb + [f"{bin_}/viewer/sketch-viewer", "--render", f"examples/{name}.jsonl", "--screenshot", png,
                           "--size", "960x360", "--layout", "both", "--material", e.get("material", "clay"),
                           "--ic", str(ic), "--sls", str(sls), "--tec", str(sls)] + extra, check=True,
                   capture_output=True)
    os.remove(f"/tmp/gallery-{name}.off")
    params = f"IC {ic}, SLS {sls}" + (f", thickness {e['thickness']} px" if "thickness" in e else "")
    rows.append((name, e["figure"], params, f"{method}, {tris} triangles", png))
with open("docs/gallery.md", "w") as f:
    f.write("# Gallery\n\n")
    f.write("The bundled sessions of `examples/`, rendered by `scripts/make-gallery.sh` "
            "(`sketch-viewer --render --layout both`): the sketch as drawn on the left, the model on the right, "
            "with the parameters the thesis used (IRC 10; SLS and IC per example, Ch. 4).\n\n")
    f.write("How they were made: `scripts/make-examples.py` synthesizes each drawing as a pen would make it "
            "(samples every 5 ms, a small wobble, pressure ramps) and writes it twice — as a session file and as "
            "the HID reports an XP-Pen Deco 01 sends for it (its firmware report-7 layout, `.hid.txt`). They were "
            "not drawn on a device; the end-to-end tests replay the traces through sketchd, its socket and a "
            "client. The leaf and the wall are IC 0 slabs (given 24 px of thickness so the grooves have depth).\n\n")
    f.write("| example | thesis figure | parameters | model |\n|---|---|---|---|\n")
    for name, fig, params, model, _ in rows:
        f.write(f"| {name} | {fig} | {params} | {model} |\n")
    f.write("\n")
    for name, fig, params, model, png in rows:
        f.write(f"## {name}\n\n![{name}: sketch and model](gallery/{name}.png)\n\n")
print("wrote docs/gallery.md and", len(rows), "renders")
