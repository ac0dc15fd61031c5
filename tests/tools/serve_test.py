#!/usr/bin/env python3
"""`sketch serve` over real sockets: what it serves (the gallery, a model's page, its files
byte for byte, the live page, /latest.json), what it refuses (paths out of the folder,
plain and %-encoded, symbolic links, hidden and temporary files, other methods, too many
connections, oversized headers) with a log line for each, and that it keeps serving
after. Then headless Chromium opens a model's page and the live page from it and the
model loads (<model-viewer>'s load event).

    serve_test.py SKETCH SOURCE_DIR OUT_DIR
"""
import os
import re
import shutil
import socket
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, finish  # noqa: E402

sketch, src, out = sys.argv[1:4]


shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
models = os.path.join(out, "models")
batch = subprocess.run([sketch, "batch", os.path.join(src, "examples/almond.jsonl"), os.path.join(src, "examples/leaf.jsonl"),
                        "-o", models, "--format", "glb,png", "--sls", "4"], capture_output=True, text=True)
if batch.returncode != 0:
    sys.exit(f"sketch batch failed ({batch.returncode}):\n{batch.stdout}{batch.stderr}")
# Bait: a secret beside the folder, a link to it inside, a hidden file and a temporary one.
secret = os.path.join(out, "secret.json")
open(secret, "w").write('{"secret": "do not serve me"}\n')
os.symlink(secret, os.path.join(models, "link.json"))
os.symlink("/etc/passwd", os.path.join(models, "passwd.png"))
open(os.path.join(models, ".hidden.png"), "w").write("hidden")
open(os.path.join(models, "half.glb.tmp"), "w").write("half a file")

log_path = os.path.join(out, "serve.log")
server = subprocess.Popen([sketch, "serve", models, "--listen", "127.0.0.1:0", "--max-connections", "6"],
                          stdout=subprocess.PIPE, stderr=open(log_path, "w"), text=True)
banner = server.stdout.readline()
print(banner.strip())
m = re.search(r"http://127\.0\.0\.1:(\d+)/", banner)
check(m is not None, "the server says where it listens")
port = int(m.group(1)) if m else 0


def request(raw, timeout=10):
    """Sends raw bytes, reads to the close: (status line, headers, body)."""
    s = socket.create_connection(("127.0.0.1", port), timeout=timeout)
    s.sendall(raw)
    data = b""
    try:
        while True:
            c = s.recv(1 << 20)
            if not c:
                break
            data += c
    except (socket.timeout, ConnectionResetError):
        pass
    s.close()
    head, _, body = data.partition(b"\r\n\r\n")
    lines = head.decode(errors="replace").split("\r\n")
    return (lines[0] if head else ""), lines[1:], body


def get(path, method="GET", extra=""):
    return request(f"{method} {path} HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n{extra}\r\n".encode())


def status(line):
    parts = line.split(" ")
    return int(parts[1]) if len(parts) > 1 and parts[1].isdigit() else 0


def log_lines():
    return open(log_path).read().splitlines()


# What it serves.
st, headers, body = get("/")
check(status(st) == 200 and b'data-models="2"' in body, f"the gallery lists both models ({st})")
check(b'href="m/almond"' in body and b'href="m/leaf"' in body, "the gallery links each model's page")
for name in ("almond", "leaf"):
    for ext in (".glb", ".png", ".session.jsonl"):
        st, headers, body = get(f"/{name}{ext}")
        want = open(os.path.join(models, name + ext), "rb").read()
        check(status(st) == 200 and body == want, f"/{name}{ext}: the file byte for byte ({st}, {len(body)} of {len(want)} bytes)")
st, headers, body = get("/almond.glb")
check(any(h.lower() == "content-type: model/gltf-binary" for h in headers), "a GLB goes out as model/gltf-binary")
st, _, body = get("/m/almond")
check(status(st) == 200 and b'src="/almond.glb"' in body and b"ar-modes=" in body and b'poster="/almond.png"' in body,
      "the model's page: <model-viewer> with AR and its poster")
st, _, body = get("/latest.json")
check(status(st) == 200 and b'"name":"' in body, f"/latest.json names the newest model ({body[:80]!r})")
st, _, body = get("/live")
check(status(st) == 200 and b"latest.json" in body, "the live page")
st, _, body = get("/model-viewer.min.js")
check(status(st) == 200 and len(body) > 100000, "<model-viewer>'s script")

# What it refuses: nothing outside the folder, whatever the spelling.
before = len(log_lines())
refusals = [
    ("/../secret.json", 404), ("/..%2fsecret.json", 404), ("/%2e%2e/secret.json", 404), ("/%2e%2e%2fsecret.json", 404),
    ("/../../../../etc/passwd", 404), ("/..%2f..%2f..%2f..%2fetc%2fpasswd", 404), ("/m/..%2f..%2fsecret.json", 404),
    ("/almond.glb%2f..%2f..%2fsecret.json", 404), ("/..\\secret.json", 404), ("/link.json", 403), ("/passwd.png", 403),
    ("/.hidden.png", 404), ("/half.glb.tmp", 404), ("/m/nobody", 404), ("/almond.json%2f", 404), ("/etc/passwd", 404),
]
for path, want in refusals:
    st, _, body = get(path)
    check(status(st) == want and b"secret" not in body and b"root:" not in body, f"{path}: {want} and nothing of the file ({st})")
for method in ("POST", "PUT", "DELETE"):
    st, _, _ = get("/almond.glb", method, "Content-Length: 3\r\n\r\nabc" if method != "DELETE" else "")
    check(status(st) == 405, f"{method}: 405 (read-only) ({st})")
time.sleep(0.3)
new = log_lines()[before:]
refused = [l for l in new if l.startswith("sketch serve: refused")]
check(len(refused) == len(refusals) + 3, f"a log line for each refusal ({len(refused)} of {len(refusals) + 3})")
check(all("from 127.0.0.1" in l for l in refused), "each names who asked")

# Bounds: oversized headers, too many connections, idle connections timed out.
st, _, _ = request(b"GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Big: " + b"a" * 20000 + b"\r\n\r\n")
check(status(st) != 200, f"20 kB of headers are not taken ({st or 'closed'})")
idle = [socket.create_connection(("127.0.0.1", port)) for _ in range(6)]
time.sleep(0.3)
st, _, _ = get("/latest.json")
check(st == "", "a seventh connection is refused while six are open")
check(any("--max-connections" in l for l in log_lines()), "and the log says why")
t0 = time.time()
idle[0].settimeout(60)
try:
    gone = idle[0].recv(1) == b""
except ConnectionResetError:
    gone = True
check(gone and time.time() - t0 < 30, f"an idle connection is closed ({time.time() - t0:.1f} s)")
for c in idle:
    c.close()
time.sleep(0.5)
st, _, _ = get("/")
check(status(st) == 200, "and it serves again once they are gone")

# A browser: the model's page and the live page load the model.
chrome = ["chromium", "--headless=new", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
          "--use-angle=swiftshader", "--disable-background-networking", "--disable-component-update", "--no-first-run",
          f"--user-data-dir={os.path.join(out, 'chrome')}", "--window-size=900,900", "--virtual-time-budget=30000"]
if shutil.which("chromium"):
    for page, name in (("/m/leaf", "leaf"), ("/live", None)):
        dom = subprocess.run(chrome + ["--dump-dom", f"http://127.0.0.1:{port}{page}"], capture_output=True, text=True,
                             timeout=180).stdout
        bodytag = re.search(r"<body[^>]*>", dom)
        bodytag = bodytag.group(0) if bodytag else ""
        print(f"{page}: {bodytag}")
        check('data-loaded="1"' in bodytag and 'data-errors="0"' in bodytag, f"{page}: the model loads in Chromium")
        if name:
            check(f'data-model="{name}"' in bodytag, f"{page}: it is {name}")
    subprocess.run(chrome + [f"--screenshot={os.path.join(out, 'model-page.png')}", f"http://127.0.0.1:{port}/m/leaf"],
                   capture_output=True, timeout=180)
elif os.environ.get("SKETCH_REQUIRE_NPM") == "1":
    check(False, "chromium is installed")
else:
    print("(no chromium: the browser part is skipped)")

server.terminate()
check(server.wait(timeout=10) == 0, "it stops on SIGTERM with status 0")
print(server.stdout.read().strip())
finish()
