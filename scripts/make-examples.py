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
# documented in ../shared/docs/hid-protocols.md §3.1), written out here: tip, barrel,
# eraser, 2 constant bits, in range, 2 constant bits, X u16 0..25400 and Y u16 0..15875
# (inches × 10⁻³ physical), pressure u16 0..8191.
DECO01_DESCRIPTOR = bytes([
    0x05, 0x0d, 0x09, 0x01, 0xa1, 0x01, 0x85, 0x07, 0x09, 0x20, 0xa1, 0x00, 0x09, 0x42, 0x09, 0x44,
    0x09, 0x45, 0x15, 0x00, 0x25, 0x01, 0x75, 0x01, 0x95, 0x03, 0x81, 0x02, 0x95, 0x02, 0x81, 0x03,
    0x09, 0x32, 0x95, 0x01, 0x81, 0x02, 0x95, 0x02, 0x81, 0x03, 0x75, 0x10, 0x95, 0x01, 0x35, 0x00,
    0xa4, 0x05, 0x01, 0x09, 0x30, 0x65, 0x13, 0x55, 0x0d, 0x46, 0x10, 0x27, 0x27, 0x38, 0x63, 0x00,
    0x00, 0x81, 0x02, 0x09, 0x31, 0x46, 0x6a, 0x18, 0x26, 0x03, 0x3e, 0x81, 0x02, 0xb4, 0x09, 0x30,
    0x45, 0x00, 0x26, 0xff, 0x1f, 0x81, 0x42, 0xc0, 0xc0])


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


def disk():
    w = Writer(3)
    w.phase("silhouette")
    w.stroke_path(curve(lambda t: (512 + 250 * math.cos(2 * math.pi * t),
                                   384 - 250 * math.sin(2 * math.pi * t)), 500))
    return w


if __name__ == "__main__":
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "examples")
    os.makedirs(here, exist_ok=True)
    for name, make in (("almond", almond), ("disk", disk)):
        w = make()
        w.save(os.path.join(here, name + ".jsonl"))
        save_trace(w, os.path.join(here, name + ".hid.txt"))
