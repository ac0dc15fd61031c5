#!/usr/bin/python3
"""A picture of what a slicer made of a model: the extruding moves of a G-code file seen
from the side (x across, z up; the layers as lines) above the same moves seen from above,
darker where more layers cross. For docs/printing.md; Debian's python3-numpy.

    gcode-picture.py MODEL.gcode OUT.png [WIDTH]
"""
import re
import struct
import sys
import zlib

import numpy as np

src, out = sys.argv[1], sys.argv[2]
width = int(sys.argv[3]) if len(sys.argv) > 3 else 900
x = y = z = e = 0.0
relative_e = False
segments = []  # (x0, y0, x1, y1, z) of each extruding move
for line in open(src):
    line = line.split(";", 1)[0].strip()
    if not line:
        continue
    if line.startswith("M83"):
        relative_e = True
    elif line.startswith("M82"):
        relative_e = False
    elif line.startswith(("G1 ", "G0 ")):
        w = dict((m.group(1), float(m.group(2))) for m in re.finditer(r"([XYZE])([-0-9.]+)", line))
        nx, ny, nz = w.get("X", x), w.get("Y", y), w.get("Z", z)
        extrudes = "E" in w and (w["E"] > 0 if relative_e else w["E"] > e)
        if extrudes and (nx, ny) != (x, y):
            segments.append((x, y, nx, ny, nz))
        if "E" in w and not relative_e:
            e = w["E"]
        x, y, z = nx, ny, nz
seg = np.array(segments)
lo_x, hi_x = min(seg[:, 0].min(), seg[:, 2].min()), max(seg[:, 0].max(), seg[:, 2].max())
lo_y, hi_y = min(seg[:, 1].min(), seg[:, 3].min()), max(seg[:, 1].max(), seg[:, 3].max())
hi_z = seg[:, 4].max()
scale = (width - 40) / (hi_x - lo_x)
side_h, top_h = int(hi_z * scale) + 30, int((hi_y - lo_y) * scale) + 30
img = np.zeros((side_h + top_h, width), dtype=np.float64)


def draw(px0, py0, px1, py1):
    n = int(max(abs(px1 - px0), abs(py1 - py0))) + 1
    xs = np.linspace(px0, px1, n).astype(int)
    ys = np.linspace(py0, py1, n).astype(int)
    ok = (xs >= 0) & (xs < width) & (ys >= 0) & (ys < img.shape[0])
    img[ys[ok], xs[ok]] += 1


for x0, y0, x1, y1, zz in seg:
    # From the side: x across, z up (the picture's top half).
    draw(20 + (x0 - lo_x) * scale, side_h - 15 - zz * scale, 20 + (x1 - lo_x) * scale, side_h - 15 - zz * scale)
    # From above.
    draw(20 + (x0 - lo_x) * scale, side_h + 15 + (hi_y - y0) * scale, 20 + (x1 - lo_x) * scale, side_h + 15 + (hi_y - y1) * scale)
shade = 255 - np.clip(np.log1p(img) / np.log1p(img.max()) * 230, 0, 230)
rgb = np.stack([shade, shade * 0.92 + 10, shade * 0.85 + 20], axis=2).clip(0, 255).astype(np.uint8)
raw = b"".join(b"\x00" + rgb[r].tobytes() for r in range(rgb.shape[0]))


def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


open(out, "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, rgb.shape[0], 8, 2, 0, 0, 0)) +
                      chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))
print(f"{out}: {len(seg)} extruding moves, {hi_x - lo_x:.1f} × {hi_y - lo_y:.1f} mm, {hi_z:.2f} mm high")
