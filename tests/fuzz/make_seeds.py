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
