#!/usr/bin/env python3
"""sketch-osc against a real OSC receiver (oscdump, liblo-tools): a replayed trace's every
sample arrives with its values, as plain /sketch/... messages and as TUIO 2.0 bundles, and
equals what `sketch decode` gives. oscdump prints doubles and floats with six decimals, so
values agree to 5e-7 (plus float32's 6e-8 for TUIO).

    osc_test.py SKETCHD SKETCH SKETCH_OSC SOURCE_DIR OUT_DIR
"""
import json
import os
import shutil
import socket
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, finish, free_port, shared_trace  # noqa: E402

sketchd, sketch, bridge, src, out = sys.argv[1:6]
if not shutil.which("oscdump"):
    if os.environ.get("SKETCH_REQUIRE_LIVE") == "1":
        sys.exit("oscdump is missing (liblo-tools, deps/debian-packages.txt)")
    print("SKIP: oscdump (liblo-tools) not installed")
    sys.exit(0)
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
trace = os.path.join(src, "examples/almond.hid.txt")


def wait_for(path, timeout=10):
    end = time.time() + timeout
    while time.time() < end and not os.path.exists(path):
        time.sleep(0.02)
    return os.path.exists(path)


def run_bridge(name, extra, replay=None, pace=("--speed", "4")):
    port = free_port(socket.SOCK_DGRAM)
    dump_path = os.path.join(out, name + ".osc.txt")
    dump = subprocess.Popen(["oscdump", "-L", str(port)], stdout=open(dump_path, "w"), stderr=subprocess.STDOUT)
    sock = os.path.join(out, name + ".sock")
    daemon = subprocess.Popen([sketchd, "--socket", sock, "--replay", replay or trace, *pace, "--wait-clients", "1",
                               "--exit-when-done", "--settings-dir", os.path.join(out, "no-settings")],
                              stdout=open(os.path.join(out, name + ".sketchd.log"), "w"), stderr=subprocess.STDOUT)
    time.sleep(0.3)  # oscdump binds its port
    check(wait_for(sock), f"{name}: sketchd listens")
    r = subprocess.run([bridge, "--socket", sock, "--to", f"127.0.0.1:{port}", *extra], capture_output=True, text=True,
                       timeout=120)
    check(r.returncode == 0, f"{name}: sketch-osc ends cleanly with the stream (exit {r.returncode}) {r.stderr}")
    check(daemon.wait(timeout=30) == 0, f"{name}: sketchd exits 0")
    time.sleep(0.5)  # the last datagrams reach oscdump
    dump.terminate()
    dump.wait()
    return [line.split() for line in open(dump_path) if line.strip()]


# What the trace decodes to offline.
dec_path = os.path.join(out, "decoded.jsonl")
subprocess.run([sketch, "decode", trace, "-o", dec_path], check=True, capture_output=True)
samples, strokes = [], 0
for line in open(dec_path):
    rec = json.loads(line)
    if rec["type"] == "sample":
        samples.append(rec)
    elif rec["type"] == "stroke_begin":
        strokes += 1
touching = [s for s in samples if s["stroke"] is not None]

# Plain OSC: /sketch/sample iihhdddffis device stroke seq t x y pressure tilt_x tilt_y buttons tool
msgs = run_bridge("osc", [])
got = [m for m in msgs if m[1] == "/sketch/sample"]
check(len(got) == len(samples), f"osc: every sample arrived: {len(got)} of {len(samples)}")
bad = 0
for m, s in zip(got, samples):
    a = m[3:]
    ok = (int(a[0]) == s["device"] and int(a[1]) == (s["stroke"] or 0) and int(a[2]) == s["seq"] and
          abs(float(a[4]) - s["x"]) <= 5e-7 and abs(float(a[5]) - s["y"]) <= 5e-7 and
          abs(float(a[6]) - s["pressure"]) <= 5e-7 and a[10] == '"%s"' % s.get("tool", "pen"))
    bad += not ok
check(bad == 0, f"osc: every sample has its device, stroke, seq, x, y, pressure and tool ({bad} differ)")
check(sum(m[1] == "/sketch/stroke/begin" for m in msgs) == strokes and
      sum(m[1] == "/sketch/stroke/end" for m in msgs) == strokes, f"osc: {strokes} strokes begin and end")
check(any(m[1] == "/sketch/device" for m in msgs), "osc: the device is announced")

# TUIO 2.0: a frame per sample, a pointer per touching sample, one session id per stroke.
msgs = run_bridge("tuio", ["--tuio"])
frames = [m for m in msgs if m[1] == "/tuio2/frm"]
ptrs = [m for m in msgs if m[1] == "/tuio2/ptr"]
check(len(frames) == len(samples), f"tuio: a frame per sample: {len(frames)} of {len(samples)}")
check(len(ptrs) == len(touching), f"tuio: a pointer per touching sample: {len(ptrs)} of {len(touching)}")
bad = 0
for m, s in zip(ptrs, touching):
    a = m[3:]
    bad += not (abs(float(a[3]) - s["x"]) <= 6e-7 and abs(float(a[4]) - s["y"]) <= 6e-7 and
                abs(float(a[8]) - s["pressure"]) <= 6e-7)
check(bad == 0, f"tuio: pointers have the samples' x, y and pressure ({bad} differ)")
check(len({m[3] for m in ptrs}) == strokes, f"tuio: one session id per stroke ({strokes})")
frame_ids = [int(m[3]) for m in frames]
check(frame_ids == list(range(1, len(frames) + 1)), "tuio: frame ids count up from 1")

# A pad: an XP-Pen Deco 03's buttons and dial (its keyboard interface, from the shared
# corpus) — every /sketch/pad message (device, control, index, value, max) is a pad
# record of sketch decode's, in order.
for pad_name in ("XP-Pen_Deco_03__dumps_frame_buttons.hid.txt", "XP-Pen_Deco_03__dumps_frame_dials.hid.txt"):
    pad_trace = shared_trace(src, "pad", pad_name)
    if not pad_trace:
        continue
    pad_dec = os.path.join(out, pad_name + ".jsonl")
    subprocess.run([sketch, "decode", pad_trace, "-o", pad_dec], check=True, capture_output=True)
    want_pads = [(r["device"], r["control"], r["index"], r["value"], r["max"]) for r in map(json.loads, open(pad_dec))
                 if r["type"] == "pad"]
    got_pads = [(int(m[3]), m[4].strip('"'), int(m[5]), int(m[6]), int(m[7])) for m in run_bridge(pad_name, [], pad_trace, ("--as-fast-as-possible",))
                if m[1] == "/sketch/pad"]
    check(bool(want_pads) and got_pads == want_pads,
          f"osc: {pad_name}: {len(got_pads)} /sketch/pad messages, sketch decode's {len(want_pads)} pad records")

# No sketchd: one clear line, exit 1.
r = subprocess.run([bridge, "--socket", os.path.join(out, "nobody.sock")], capture_output=True, text=True)
check(r.returncode == 1 and r.stderr.startswith("sketch-osc: cannot connect to sketchd") and r.stderr.count("\n") == 1,
      f"no sketchd: one line and exit 1: {r.stderr!r}")
r = subprocess.run([bridge, "--to", "nowhere"], capture_output=True, text=True)
check(r.returncode == 1 and "must be HOST:PORT" in r.stderr, f"a bad --to is refused: {r.stderr!r}")

finish()
