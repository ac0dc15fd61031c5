#!/usr/bin/env python3
"""Seeds for the fuzz targets from the data in the repository (configure time, by
tests/fuzz/CMakeLists.txt): every report descriptor ("R:" line) and trace in tests/data
and examples, every session file, packets of the binary protocol, settings files.

    make_seeds.py SOURCE_DIR OUT_DIR
"""
import glob
import os
import struct
import sys

src, out = sys.argv[1:3]
traces = sorted(set(glob.glob(f"{src}/tests/data/**/*.hid.txt", recursive=True) + glob.glob(f"{src}/examples/*.hid.txt")))
sessions = sorted(glob.glob(f"{src}/examples/*.jsonl"))


def put(target, name, data):
    d = os.path.join(out, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


for t in traces:
    name = os.path.basename(t)
    text = open(t, "rb").read()
    put("trace", name, text[:16384])  # the head: header lines and the first reports
    for k, line in enumerate(l for l in text.decode(errors="replace").splitlines() if l.startswith("R: ")):
        hexes = line.split()[2:]
        put("descriptor", f"{name}.{k}.bin", bytes(int(h, 16) for h in hexes))
for s in sessions:
    put("session", os.path.basename(s), open(s, "rb").read()[:16384])


def record(kind, body):
    return struct.pack("<HH", kind, 4 + len(body)) + body


hello = record(0x01, struct.pack("<HHI", 1, 1, 1))
welcome = record(0x02, struct.pack("<HHIIIq", 1, 1, 1, 1, 0, 123456))
device = record(0x10, struct.pack("<IHHffiiiH", 1, 0x28BD, 0x0042, 254.0, 158.75, 25400, 15875, 8191, 5) + b"Deco1")
sample = record(0x20, struct.pack("<IIQqdddIffIBBHI", 1, 1, 7, 1000, 0.5, 0.25, 0.75, 6000, 10.0, -5.0, 1, 0, 0, 0, 1))
begin = record(0x21, struct.pack("<IIq", 1, 1, 1000))
end = record(0x22, struct.pack("<IIqBBH", 1, 1, 2000, 0, 0, 0))
pad = record(0x40, struct.pack("<IqBBHii", 1, 3000, 0, 0, 2, 1, 1))
put("wire", "hello", hello)
put("wire", "welcome", welcome)
put("wire", "stream", device + begin + sample + sample + end + pad)
put("wire", "error", record(0x03, struct.pack("<HH", 3, 0) + b"too slow"))

put("settings", "example.json", open(f"{src}/docs/settings.md").read().split("```json\n")[1].split("```")[0].encode())
put("settings", "empty.json", b"{}")
put("settings", "curve.json", b'{"pressure_curve": [10, 60, 40, 95], "tip_threshold": 0.05}')
put("settings", "bad.json", b'{\n "rotation": 45\n}')

# Images as `sketch sfs` reads them (PGM P5 and P2, PNG gray 8-bit) and PFM height fields.
import json
import zlib


def png_gray(w, h, pixels):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)
    rows = b"".join(b"\x00" + bytes(pixels[y * w:(y + 1) * w]) for y in range(h))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))


ramp = [(x * 37 + y * 11) % 256 for y in range(6) for x in range(8)]
put("image", "ramp.pgm", b"P5\n8 6\n255\n" + bytes(ramp))
put("image", "ramp_text.pgm", b"P2\n# a comment\n8 6\n255\n" + " ".join(map(str, ramp)).encode() + b"\n")
put("image", "ramp.png", png_gray(8, 6, ramp))
put("image", "ramp.pfm", b"Pf\n4 3\n-1.0\n" + struct.pack("<12f", *[0.1 * k for k in range(12)]))

# Device tables: slices of whole entries of the generated one (ours with quirks and init
# reports come first; imported ones further on).
table = json.load(open(f"{src}/hid/data/devices.json"))
for k in range(0, len(table["devices"]), 96):
    part = {"version": table["version"], "devices": table["devices"][k:k + 4]}
    put("device_table", f"entries_{k}.json", json.dumps(part, indent=1).encode()[:16384])

# Pads (fuzz_pad): each descriptor of tests/data with the first reports of its trace, for
# the device ids of fuzz_pad.cpp's table (0 the XP-Pen Deco 03, 4 the PTH-660, 6 the
# shared Huion id), and the table's own descriptors alone (length 0).
for t in traces:
    name = os.path.basename(t)
    lines = open(t, "rb").read().decode(errors="replace").splitlines()
    desc = next((bytes(int(h, 16) for h in l.split()[2:]) for l in lines if l.startswith("R: ")), b"")
    reports = b""
    for l in [l for l in lines if l.startswith("E: ")][:24]:
        r = bytes(int(h, 16) for h in l.split()[3:])[:255]
        reports += bytes([len(r)]) + r + bytes([20])
    for idx in (0, 4, 6):
        put("pad", f"{name}.{idx}.bin", bytes([idx]) + struct.pack("<H", len(desc)) + desc + reports)
for idx, report in ((1, bytes([0x05, 0, 0, 0, 1, 0])), (3, bytes([0x09, 0x42, 0, 1, 4, 0, 0, 0, 0])),
                    (7, bytes([0x02, 0x80, 0x54, 0xf0, 0x34, 0x06, 0x00, 0x02, 0, 0]))):
    put("pad", f"table-{idx}.bin", bytes([idx, 0, 0]) + (bytes([len(report)]) + report + bytes([20])) * 4)
