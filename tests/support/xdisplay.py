"""What the tests of real windows share: the programs they need, an X display of their
own (Xvfb), its mouse and keys (xdotool), and PNG files read back without any imaging
library.

    from xdisplay import Pointer, read_png, read_ui_map, require_tools, required, start_xvfb
"""
import json
import os
import shutil
import subprocess
import sys
import time
import zlib


def required():
    """Whether what a test needs must be there (SKETCH_REQUIRE_LIVE=1, as .ci/run sets):
    then a missing piece fails the test rather than skipping it."""
    return os.environ.get("SKETCH_REQUIRE_LIVE") == "1"


def require_tools(*tools):
    """Exits the test when one of these programs is missing: "SKIP: ..." (exit 0), or a
    failure naming it where required()."""
    for tool in tools:
        if not shutil.which(tool):
            if required():
                sys.exit(f"{tool} is missing (deps/debian-packages.txt)")
            print(f"SKIP: {tool} not installed")
            sys.exit(0)


class Pointer:
    """The mouse and keys of the display in `env` (start_xvfb's), through xdotool."""

    def __init__(self, env):
        self.env = env

    def xdo(self, *args):
        subprocess.run(["xdotool", *map(str, args)], env=self.env, check=True)

    def stroke(self, points, pause=0.008):
        """Button 1 down at points[0], dragged through the rest `pause` s apart, up at the last."""
        self.xdo("mousemove", round(points[0][0]), round(points[0][1]))
        self.xdo("mousedown", 1)
        for x, y in points[1:]:
            self.xdo("mousemove", round(x), round(y))
            time.sleep(pause)
        self.xdo("mouseup", 1)


def start_xvfb(out, screen):
    """Starts Xvfb on a free display (screen "WxHxD"); returns (process, environment with
    DISPLAY). Exits the test naming what Xvfb said when it does not come up."""
    r, w = os.pipe()
    log = os.path.join(out, "xvfb.log")
    xvfb = subprocess.Popen(["Xvfb", "-displayfd", str(w), "-screen", "0", screen, "-nolisten", "tcp", "-noreset"],
                            pass_fds=[w], stdout=subprocess.DEVNULL, stderr=open(log, "w"))
    os.close(w)
    # Read to the newline, and keep the pipe open: Xvfb may write in pieces, and dies of a
    # write to a closed pipe ("Cannot write display number").
    number = b""
    while not number.endswith(b"\n"):
        piece = os.read(r, 16)
        if not piece:
            sys.exit(f"Xvfb did not start: {open(log).read()}")
        number += piece
    env = dict(os.environ, DISPLAY=":" + number.decode().strip())
    # The number comes as the server starts listening; wait until a client gets in.
    for _ in range(100):
        if subprocess.run(["xdotool", "getdisplaygeometry"], env=env, capture_output=True).returncode == 0:
            return xvfb, env
        time.sleep(0.1)
    xvfb.kill()
    sys.exit(f"Xvfb on {env['DISPLAY']} does not answer (exit {xvfb.poll()}): {open(log).read()}")


def read_ui_map(path):
    """The viewer's --ui-map (its widgets' rectangles and state), or None while it is being
    (re)written or not yet there."""
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def read_png(path):
    """(width, height, bytes per pixel, rows of RGB(A) bytes) of an 8-bit non-interlaced PNG."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, w = 8, b"", 0
    while pos < len(data):
        n = int.from_bytes(data[pos:pos + 4], "big")
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype = int.from_bytes(body[0:4], "big"), int.from_bytes(body[4:8], "big"), body[8], body[9]
            assert depth == 8 and ctype in (2, 6)
            bpp = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw, rows, prev = zlib.decompress(idat), [], bytearray(w * bpp)
    stride = w * bpp
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
            if f == 1: line[i] = (line[i] + a) & 255
            elif f == 2: line[i] = (line[i] + b) & 255
            elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, bpp, rows
