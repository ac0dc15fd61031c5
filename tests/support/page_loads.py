#!/usr/bin/python3
"""Opens a page in headless Chromium and waits, in real time, until its <body> says the
model loaded (data-loaded ≥ 1, as Sketchform's pages count <model-viewer>'s load
events) or said an error, through the DevTools protocol (Debian's python3-websockets).
--dump-dom's virtual time does not wait for a texture's decoding; this does.
Prints the body's data attributes as JSON; exit 0 when loaded, 1 when not.

    page_loads.py URL [--screenshot OUT.png] [--timeout SECONDS] [--size WxH]
"""
import argparse
import asyncio
import base64
import json
import os
import shutil
import subprocess
import tempfile
import time
import urllib.request

import websockets

p = argparse.ArgumentParser()
p.add_argument("url")
p.add_argument("--screenshot")
p.add_argument("--timeout", type=float, default=120)
p.add_argument("--size", default="900x900")
args = p.parse_args()

profile = tempfile.mkdtemp(prefix="sketch-chrome-")
w, h = args.size.split("x")
chrome = subprocess.Popen(["chromium", "--headless=new", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
                           "--use-angle=swiftshader", "--disable-background-networking", "--disable-component-update",
                           "--no-first-run", "--disable-sync", f"--user-data-dir={profile}", f"--window-size={w},{h}",
                           "--remote-debugging-port=0", "about:blank"],
                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


async def main():
    port_file = os.path.join(profile, "DevToolsActivePort")
    end = time.time() + 60
    while time.time() < end and not (os.path.exists(port_file) and open(port_file).read().strip()):
        await asyncio.sleep(0.1)
    port = int(open(port_file).read().split()[0])
    targets = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list"))
    page = next(t for t in targets if t["type"] == "page")
    async with websockets.connect(page["webSocketDebuggerUrl"], max_size=64 << 20) as ws:
        counter = 0

        async def call(method, **params):
            nonlocal counter
            counter += 1
            await ws.send(json.dumps({"id": counter, "method": method, "params": params}))
            while True:
                reply = json.loads(await ws.recv())
                if reply.get("id") == counter:
                    return reply.get("result", {})

        await call("Page.enable")
        await call("Page.navigate", url=args.url)
        data, end = {}, time.time() + args.timeout
        while time.time() < end:
            r = await call("Runtime.evaluate", expression="JSON.stringify(document.body ? document.body.dataset : {})",
                           returnByValue=True)
            data = json.loads(r.get("result", {}).get("value") or "{}")
            if int(data.get("loaded", "0") or 0) >= 1 or int(data.get("errors", "0") or 0) >= 1:
                break
            await asyncio.sleep(0.5)
        if args.screenshot:
            await asyncio.sleep(1.5)  # a frame or two of the model after its load event
            shot = await call("Page.captureScreenshot", format="png")
            open(args.screenshot, "wb").write(base64.b64decode(shot["data"]))
        return data


try:
    data = asyncio.run(main())
finally:
    chrome.kill()
    chrome.wait()
    shutil.rmtree(profile, ignore_errors=True)
print(json.dumps(data))
raise SystemExit(0 if int(data.get("loaded", "0") or 0) >= 1 and int(data.get("errors", "0") or 0) == 0 else 1)
