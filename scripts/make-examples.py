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


def disk():
    w = Writer(3)
    w.phase("silhouette")
    w.stroke_path(curve(lambda t: (512 + 250 * math.cos(2 * math.pi * t),
                                   384 - 250 * math.sin(2 * math.pi * t)), 500))
    return w


if __name__ == "__main__":
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "examples")
    os.makedirs(here, exist_ok=True)
    almond().save(os.path.join(here, "almond.jsonl"))
    disk().save(os.path.join(here, "disk.jsonl"))
