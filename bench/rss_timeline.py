#!/usr/bin/env python3
"""A command's resident memory over time: VmRSS from /proc every 3 ms, printed whenever
it has moved by 8 MB or more, then the peak. For where a build's memory goes (and so its
first-touch page faults, docs/performance.md).

    bench/rss_timeline.py COMMAND [ARGS...]
"""
import subprocess
import sys
import time

if len(sys.argv) < 2:
    sys.exit(__doc__)
p = subprocess.Popen(sys.argv[1:], stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
t0 = time.time()
samples = []
while p.poll() is None:
    try:
        with open(f"/proc/{p.pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS"):
                    samples.append((time.time() - t0, int(line.split()[1]) // 1024))
    except OSError:
        pass
    time.sleep(0.003)
out = p.stdout.read().decode(errors="replace").splitlines()
if out:
    print(out[0])
last = None
for t, mb in samples:
    if last is None or abs(mb - last) >= 8:
        print(f"{t * 1000:7.0f} ms {mb:5d} MB")
        last = mb
if samples:
    print("peak", max(mb for _, mb in samples), "MB")
sys.exit(p.returncode)
