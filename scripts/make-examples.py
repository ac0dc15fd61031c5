#!/usr/bin/env python3
"""Synthesizes the bundled example sessions in examples/ (deterministic).

Each session is what a pen on an XP-Pen Deco 01 (254 x 158.75 mm, 8191 pressure
levels) would produce: samples every 5 ms along the outline at a hand's speed, with a
small deterministic wobble, then shading strokes inside. Re-run to regenerate:
    python3 scripts/make-examples.py
"""
import json
import math
import os
import random

W_MM, H_MM = 254.0, 158.75
CANVAS = (1024, 768)


def canvas_to_tablet(px, py):
    # Inverse of the aspect-keeping fit of the tablet into the 1024x768 canvas.
    s = min(CANVAS[0] / W_MM, CANVAS[1] / H_MM)
    w, h = W_MM * s, H_MM * s
    ox, oy = (CANVAS[0] - w) / 2, (CANVAS[1] - h) / 2
    return (px - ox) / w, (py - oy) / h


class Writer:
    def __init__(self, seed):
        self.lines = [{"type": "session", "version": 1},
                      {"type": "device", "device": 1, "name": "XP-Pen Deco 01 (synthesized)",
                       "vendor_id": 0x28BD, "product_id": 0x0042, "width_mm": W_MM,
                       "height_mm": H_MM, "max_pressure": 8191}]
        self.t = 1_000_000
        self.seq = 0
        self.stroke = 0
        self.rng = random.Random(seed)

    def phase(self, name):
        self.lines.append({"type": "phase", "phase": name})

    def stroke_path(self, pts, tool="pen", pressure=0.6):
        self.stroke += 1
        self.lines.append({"type": "stroke_begin", "device": 1, "stroke": self.stroke, "t_us": self.t})
        n = len(pts)
        for i, (px, py) in enumerate(pts):
            x, y = canvas_to_tablet(px + self.rng.uniform(-0.4, 0.4), py + self.rng.uniform(-0.4, 0.4))
            ramp = min(1.0, (i + 1) / 8, (n - i) / 8)
            p = max(0.0, min(1.0, pressure * ramp + self.rng.uniform(-0.03, 0.03)))
            self.seq += 1
            self.lines.append({"type": "sample", "device": 1, "stroke": self.stroke, "seq": self.seq,
                               "t_us": self.t, "x": round(min(1, max(0, x)), 6),
                               "y": round(min(1, max(0, y)), 6),
                               "pressure": round(p, 4), "tilt_x": -12.0, "tilt_y": 8.0,
                               "buttons": 0, "tool": tool})
            self.t += 5000
        self.lines.append({"type": "stroke_end", "device": 1, "stroke": self.stroke, "t_us": self.t})
        self.t += 300_000

    def save(self, path):
        with open(path, "w") as f:
            for rec in self.lines:
                f.write(json.dumps(rec, separators=(",", ":")) + "\n")


# A report descriptor in the layout of the XP-Pen Deco 01's firmware pen report 7 (as
# documented in ../shared/docs/hid-protocols.md §3.1): its one copy is the R: line of
# tests/data/descriptors/XPPen_Deco01_report7.hid.txt, which the C++ tests read too.
def deco01_descriptor():
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "data", "descriptors",
                        "XPPen_Deco01_report7.hid.txt")
    for line in open(path):
        if line.startswith("R: "):
            n, *hexes = line.split()[1:]
            assert len(hexes) == int(n), path
            return bytes(int(h, 16) for h in hexes)
    raise SystemExit(f"{path}: no R: line")


DECO01_DESCRIPTOR = deco01_descriptor()


def save_trace(writer, path):
    """The same drawing as the HID reports an XP-Pen Deco 01 sends (firmware mode, report
    7): hover reports before and after each stroke, tip reports along it, an out-of-range
    report between strokes. Byte 1 has bit 7 set, as the firmware does (a 'constant' bit)."""
    lines = ["# synthesized by scripts/make-examples.py from the session of the same name",
             "# XP-Pen Deco 01 (synthesized)",
             "R: %d %s" % (len(DECO01_DESCRIPTOR), " ".join("%02x" % b for b in DECO01_DESCRIPTOR)),
             "N: UGEE DECO 01", "I: 3 28bd 0042"]
    t0 = None
    def report(t_us, x, y, p, tip, in_range=True):
        nonlocal t0
        if t0 is None:
            t0 = t_us
        t = t_us - t0
        X, Y, P = round(x * 25400), round(y * 15875), round(p * 8191)
        b1 = 0x80 | (0x20 if in_range else 0) | (0x01 if tip else 0)
        data = [0x07, b1, X & 255, X >> 8, Y & 255, Y >> 8, P & 255, P >> 8]
        lines.append("E: %06d.%06d 8 %s" % (t // 1000000, t % 1000000, " ".join("%02x" % b for b in data)))
    samples = {}
    for rec in writer.lines:
        if rec["type"] == "sample":
            samples.setdefault(rec["stroke"], []).append(rec)
    for stroke in sorted(samples):
        ss = samples[stroke]
        first, last = ss[0], ss[-1]
        for k in range(3, 0, -1):  # hovering in
            report(first["t_us"] - 5000 * k, first["x"], first["y"], 0, False)
        for r in ss:
            report(r["t_us"], r["x"], r["y"], max(r["pressure"], 0.05), True)
        for k in range(1, 4):  # lifting off
            report(last["t_us"] + 5000 * k, last["x"], last["y"], 0, False)
        report(last["t_us"] + 20000, last["x"], last["y"], 0, False, in_range=False)
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def curve(fn, n):
    return [fn(i / n) for i in range(n + 1)]


def line(a, b, step=3.0):
    n = max(2, int(math.dist(a, b) / step))
    return [(a[0] + (b[0] - a[0]) * i / n, a[1] + (b[1] - a[1]) * i / n) for i in range(n + 1)]


def almond():
    w = Writer(7)
    cx, cy = 512, 384
    w.phase("silhouette")
    # Side view of an almond: a lens, pointed at the right end.
    def outline(t):
        a = 2 * math.pi * t
        x = 330 * math.cos(a)
        y = 170 * math.sin(a) * (0.62 + 0.38 * math.cos(a * 0.5 + 0.0) ** 2) * (1 - 0.25 * (x / 330))
        return cx + x, cy + y
    w.stroke_path(curve(outline, 600))
    w.phase("shading")
    rng = random.Random(11)
    for k in range(14):
        y0 = cy - 110 + 16 * k
        x0 = cx - 240 + rng.uniform(-20, 20)
        pts = []
        for i in range(70):
            pts.append((x0 + 7 * i, y0 + 10 * math.sin(i / 5 + k) + rng.uniform(-2, 2)))
        w.stroke_path(pts, pressure=0.5)
    return w


def dress():
    # Fig. 4.10: a sand-glass silhouette (bodice, waist, flaring skirt); straight folds in
    # the skirt. The thesis: SLS 1, IC 0.7.
    w = Writer(21)
    w.phase("silhouette")
    right = [(560, 150), (585, 260), (545, 360), (600, 470), (690, 600), (720, 650)]
    pts = right + [(512 + (512 - x), y) for x, y in reversed(right)]
    pts = [(x, y) for x, y in pts]
    w.stroke_path(closed_polyline(pts))
    w.phase("shading")
    for k in range(-4, 5):
        w.stroke_path(line((512 + 14 * k, 430), (512 + 38 * k, 640), 4), pressure=0.7)
    return w


def fish():
    # Fig. 4.16: body and tail, monotone along x; scales as diamond cross-hatching (IC 0.6).
    w = Writer(5)
    w.phase("silhouette")
    def outline(t):
        a = 2 * math.pi * t
        x = math.cos(a)
        body = 150 * math.sin(a) * (1 - 0.35 * (x + 1) / 2) ** 1.4
        X = 440 + 300 * x
        if x < -0.55:  # the tail flares out again
            body = math.copysign(abs(body) + 260 * (-0.55 - x), body)
        return X, 384 + body
    w.stroke_path(curve(outline, 700))
    w.phase("shading")
    for k in range(-5, 6):
        w.stroke_path(line((360 + 45 * k, 250), (480 + 45 * k, 520), 4), pressure=0.6)
        w.stroke_path(line((480 + 45 * k, 250), (360 + 45 * k, 520), 4), pressure=0.6)
    return w


def leaf():
    # Fig. 4.19: a pointed leaf and its veins; IC 0 (a slab).
    w = Writer(8)
    w.phase("silhouette")
    w.stroke_path(curve(lambda t: (512 + 340 * math.cos(2 * math.pi * t),
                                   384 + 150 * math.sin(2 * math.pi * t) * abs(math.sin(math.pi * t)) ** 0.3), 600))
    w.phase("shading")
    w.stroke_path(line((200, 384), (840, 384), 4), pressure=0.9)
    for k in range(1, 7):
        x = 220 + 95 * k
        w.stroke_path(line((x, 384), (x + 60, 384 - 90 + 6 * k), 4), pressure=0.7)
        w.stroke_path(line((x, 384), (x + 60, 384 + 90 - 6 * k), 4), pressure=0.7)
    return w


def wall():
    # Fig. 4.22: a wall and its mortar lines; IC 0 (a slab).
    w = Writer(9)
    w.phase("silhouette")
    w.stroke_path(closed_polyline([(220, 220), (804, 220), (804, 548), (220, 548)]))
    w.phase("shading")
    for r in range(1, 6):
        y = 220 + 55 * r
        w.stroke_path(line((225, y), (800, y), 4), pressure=0.8)
    for r in range(6):
        y0, y1 = 220 + 55 * r, 220 + 55 * (r + 1)
        off = 0 if r % 2 == 0 else 48
        for x in range(260 + off, 800, 96):
            w.stroke_path(line((x, y0 + 3), (x, min(y1, 545) - 3), 4), pressure=0.8)
    return w


def convex():
    # Figs. 4.1–4.3: convex outlines (IC 0.2).
    w = Writer(12)
    w.phase("silhouette")
    hexagon = [(512 + 280 * math.cos(math.pi * k / 3), 384 + 230 * math.sin(math.pi * k / 3)) for k in range(6)]
    w.stroke_path(closed_polyline(hexagon))
    return w


def concave():
    # Figs. 4.4–4.5: a concave but monotone outline, a bone (IC 0.2).
    w = Writer(13)
    w.phase("silhouette")
    def bone(t):
        a = 2 * math.pi * t
        x = math.cos(a)
        waist = 1 - 0.55 * math.exp(-(x / 0.45) ** 2)
        return 512 + 340 * x, 384 + 170 * math.sin(a) * waist
    w.stroke_path(curve(bone, 600))
    return w


def complex_():
    # Fig. 4.6: a self-crossing outline that is still monotone: a figure eight along x.
    w = Writer(14)
    w.phase("silhouette")
    w.stroke_path(curve(lambda t: (512 + 330 * math.sin(2 * math.pi * t),
                                   384 + 150 * math.sin(4 * math.pi * t)), 700))
    return w


def hand():
    # Beyond the thesis (the general method): a hand, branching, not monotone.
    w = Writer(15)
    w.phase("silhouette")
    w.stroke_path(closed_polyline([(380, 700), (640, 700), (660, 420), (760, 330), (730, 300), (640, 370),
                                   (640, 150), (600, 150), (590, 350), (570, 110), (530, 110), (520, 340),
                                   (500, 120), (460, 120), (460, 350), (430, 170), (390, 170), (400, 420)]))
    return w


def closed_polyline(corners, step=3.0):
    pts = []
    for k in range(len(corners)):
        pts += line(corners[k], corners[(k + 1) % len(corners)], step)[:-1]
    return pts


def disk():
    w = Writer(3)
    w.phase("silhouette")
    w.stroke_path(curve(lambda t: (512 + 250 * math.cos(2 * math.pi * t),
                                   384 - 250 * math.sin(2 * math.pi * t)), 500))
    return w


if __name__ == "__main__":
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "examples")
    os.makedirs(here, exist_ok=True)
    for name, make in (("almond", almond), ("disk", disk), ("dress", dress), ("fish", fish), ("leaf", leaf),
                       ("wall", wall), ("convex", convex), ("concave", concave), ("complex", complex_),
                       ("hand", hand)):
        w = make()
        w.save(os.path.join(here, name + ".jsonl"))
        save_trace(w, os.path.join(here, name + ".hid.txt"))
