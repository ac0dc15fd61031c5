#!/usr/bin/env python3
"""sketch-ws read by a page in headless Chromium and by a Python `websockets` client at
once: both get every record of a replayed trace, and their samples are those `sketch
decode` gives (JSON doubles print their shortest round trip, so x, y and pressure are
equal, not close). A page from another origin is refused; a native client (no Origin)
is not.

    websocket_test.py SKETCHD SKETCH SKETCH_WS SOURCE_DIR OUT_DIR
"""
import http.server
import json
import os
import shutil
import socket
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, finish, free_port, shared_trace  # noqa: E402

sketchd, sketch, bridge, src, out = sys.argv[1:6]
require = os.environ.get("SKETCH_REQUIRE_NPM") == "1" or os.environ.get("SKETCH_REQUIRE_LIVE") == "1"
debian_python = "/usr/bin/python3"
have_ws = subprocess.run([debian_python, "-c", "import websockets"], capture_output=True).returncode == 0
if not shutil.which("chromium") or not have_ws:
    if require:
        sys.exit("chromium or python3-websockets is missing (deps/debian-packages.txt)")
    print("SKIP: chromium or python3-websockets not installed")
    sys.exit(0)
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
trace = os.path.join(src, "examples/almond.hid.txt")


CLIENT = r'''
import asyncio, sys, websockets
async def main(url, out, origin):
    kw = {"origin": origin} if origin else {}
    try:
        async with websockets.connect(url, max_queue=None, **kw) as ws:
            with open(out, "w") as f:
                async for m in ws:
                    f.write(m + "\n")
    except websockets.exceptions.InvalidStatusCode as e:
        print("refused", e.status_code)
        sys.exit(3)
asyncio.run(main(sys.argv[1], sys.argv[2], sys.argv[3] if len(sys.argv) > 3 else None))
'''
PAGE = r'''<!doctype html><html><body><script>
const ws = new WebSocket("ws://127.0.0.1:" + new URLSearchParams(location.search).get("ws"));
const lines = [];
ws.onmessage = (e) => lines.push(e.data);
ws.onclose = (e) => fetch("/result", {method: "POST", body: JSON.stringify({code: e.code, lines})});
ws.onerror = () => fetch("/result", {method: "POST", body: JSON.stringify({error: true, lines})});
</script></body></html>'''

client_py = os.path.join(out, "client.py")
open(client_py, "w").write(CLIENT)
result = {}


class Handler(http.server.BaseHTTPRequestHandler):
    def do_GET(self):
        body = PAGE.encode()
        self.send_response(200)
        self.send_header("Content-Type", "text/html")
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        self.wfile.write(body)

    def do_POST(self):
        n = int(self.headers["Content-Length"])
        result["page"] = json.loads(self.rfile.read(n))
        self.send_response(204)
        self.end_headers()

    def log_message(self, *args):
        pass


http_port, ws_port = free_port(), free_port()
server = http.server.ThreadingHTTPServer(("127.0.0.1", http_port), Handler)
threading.Thread(target=server.serve_forever, daemon=True).start()

sock = os.path.join(out, "s.sock")
daemon = subprocess.Popen([sketchd, "--socket", sock, "--replay", trace, "--speed", "4", "--wait-clients", "1",
                           "--exit-when-done", "--settings-dir", os.path.join(out, "no-settings")],
                          stdout=open(os.path.join(out, "sketchd.log"), "w"), stderr=subprocess.STDOUT)
ws = subprocess.Popen([bridge, "--socket", sock, "--listen", f"127.0.0.1:{ws_port}", "--wait-clients", "2", "-v"],
                      stdout=open(os.path.join(out, "sketch-ws.log"), "w"), stderr=subprocess.STDOUT)
url = f"ws://127.0.0.1:{ws_port}"
for _ in range(100):  # listening
    try:
        socket.create_connection(("127.0.0.1", ws_port), timeout=1).close()
        break
    except OSError:
        time.sleep(0.05)

# Another site's page: refused with 403 (and it does not count as a client).
def upgrade_status(origin):
    c = socket.create_connection(("127.0.0.1", ws_port), timeout=10)
    c.sendall(("GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
               "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
               f"Origin: {origin}\r\n\r\n").encode())
    status = c.recv(4096).split(b"\r\n", 1)[0].decode(errors="replace")
    c.close()
    return status


status = upgrade_status("http://evil.example")
check(" 403 " in status, f"a page from http://evil.example is refused: {status}")

native = subprocess.Popen([debian_python, client_py, url, os.path.join(out, "native.txt")])
chrome = subprocess.Popen(["chromium", "--headless=new", "--no-sandbox", "--disable-gpu",
                           f"--user-data-dir={os.path.join(out, 'chrome')}",
                           f"http://127.0.0.1:{http_port}/page.html?ws={ws_port}"],
                          stdout=subprocess.DEVNULL, stderr=open(os.path.join(out, "chrome.log"), "w"))
try:
    check(native.wait(timeout=120) == 0, "the Python client reads to the end")
    end = time.time() + 60
    while "page" not in result and time.time() < end:
        time.sleep(0.1)
    check("page" in result, "the page reports what it got")
finally:
    chrome.kill()
    chrome.wait()
check(ws.wait(timeout=30) == 0, "sketch-ws exits 0 when sketchd's stream ends and its clients have it all")
check(daemon.wait(timeout=30) == 0, "sketchd exits 0")
server.shutdown()

dec_path = os.path.join(out, "decoded.jsonl")
subprocess.run([sketch, "decode", trace, "-o", dec_path], check=True, capture_output=True)
want = [json.loads(l) for l in open(dec_path)]


def samples(records):
    return [(r["stroke"], r["x"], r["y"], r["pressure"], r["tool"]) for r in records if r["type"] == "sample"]


def kinds(records, kind):
    return sum(r["type"] == kind for r in records)


for name, lines in (("python", open(os.path.join(out, "native.txt")).read().splitlines()),
                    ("chromium", result.get("page", {}).get("lines", []))):
    got = [json.loads(l) for l in lines]
    check(bool(got) and got[0] == {"type": "session", "version": 1}, f"{name}: the stream opens with the session header")
    check(samples(got) == samples(want), f"{name}: {len(samples(got))} samples, equal to sketch decode's {len(samples(want))}")
    check(kinds(got, "stroke_begin") == kinds(want, "stroke_begin") == kinds(got, "stroke_end"),
          f"{name}: {kinds(got, 'stroke_begin')} strokes begin and end")
    check(kinds(got, "dropped") == 0, f"{name}: nothing dropped")
check(result.get("page", {}).get("code") == 1000, f"chromium: closed normally (code {result.get('page', {}).get('code')})")

# A pad: an XP-Pen Deco 03's buttons and dial (its keyboard interface, from the shared
# corpus), to a native client — its pad records are sketch decode's, in order.
for pad_name in ("XP-Pen_Deco_03__dumps_frame_buttons.hid.txt", "XP-Pen_Deco_03__dumps_frame_dials.hid.txt"):
    pad_trace = shared_trace(src, "pad", pad_name)
    if not pad_trace:
        continue
    psock, pport = os.path.join(out, "pad.sock"), free_port()
    pd = subprocess.Popen([sketchd, "--socket", psock, "--replay", pad_trace, "--as-fast-as-possible", "--wait-clients", "1",
                           "--exit-when-done", "--settings-dir", os.path.join(out, "no-settings")],
                          stdout=open(os.path.join(out, pad_name + ".sketchd.log"), "w"), stderr=subprocess.STDOUT)
    pw = subprocess.Popen([bridge, "--socket", psock, "--listen", f"127.0.0.1:{pport}", "--wait-clients", "1"],
                          stdout=open(os.path.join(out, pad_name + ".ws.log"), "w"), stderr=subprocess.STDOUT)
    for _ in range(100):
        try:
            socket.create_connection(("127.0.0.1", pport), timeout=1).close()
            break
        except OSError:
            time.sleep(0.05)
    got_path = os.path.join(out, pad_name + ".got.txt")
    client = subprocess.run([debian_python, client_py, f"ws://127.0.0.1:{pport}", got_path], timeout=120)
    check(client.returncode == 0 and pw.wait(timeout=30) == 0 and pd.wait(timeout=30) == 0,
          f"{pad_name}: client, sketch-ws and sketchd end cleanly")
    pad_dec = os.path.join(out, pad_name + ".jsonl")
    subprocess.run([sketch, "decode", pad_trace, "-o", pad_dec], check=True, capture_output=True)
    pads = lambda recs: [(r["device"], r["control"], r["index"], r["value"], r["max"]) for r in recs if r["type"] == "pad"]
    want_pads = pads(map(json.loads, open(pad_dec)))
    got_pads = pads(json.loads(l) for l in open(got_path) if l.strip())
    check(bool(want_pads) and got_pads == want_pads,
          f"python: {pad_name}: {len(got_pads)} pad records, sketch decode's {len(want_pads)}")
    if os.path.exists(psock):
        os.unlink(psock)

r = subprocess.run([bridge, "--listen", "nowhere"], capture_output=True, text=True)
check(r.returncode == 1 and "must be ADDRESS:PORT" in r.stderr, f"a bad --listen is refused: {r.stderr!r}")

finish()
