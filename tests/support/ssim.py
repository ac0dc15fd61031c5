#!/usr/bin/python3
"""SSIM (Wang et al. 2004: an 11×11 Gaussian window, σ = 1.5, C1 = (0.01·255)², C2 =
(0.03·255)²) of two renders' luminance (Rec. 709), averaged over the pixels where either
render shows the model (differs from the background, the top-left pixel's colour, by more
than 8 of 255). Debian's python3-numpy.

    ssim.py A.png B.png   → prints the SSIM, the model's pixel count and the mean absolute
                            luminance difference there (of 255)
"""
import sys
import zlib

import numpy as np


def read_png(path):
    data = open(path, "rb").read()
    pos, idat = 8, b""
    while pos < len(data):
        n = int.from_bytes(data[pos:pos + 4], "big")
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype = int.from_bytes(body[0:4], "big"), int.from_bytes(body[4:8], "big"), body[8], body[9]
            assert depth == 8 and ctype in (2, 6), "8-bit RGB(A) PNGs only"
            bpp = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw = np.frombuffer(zlib.decompress(idat), dtype=np.uint8).reshape(h, w * bpp + 1)
    out = np.zeros((h, w * bpp), dtype=np.int32)
    prev = np.zeros(w * bpp, dtype=np.int32)
    for y in range(h):
        f, line = raw[y, 0], raw[y, 1:].astype(np.int32)
        if f == 0:
            cur = line
        elif f == 2:
            cur = (line + prev) & 255
        else:  # 1, 3, 4 depend on the left neighbour: byte by byte
            cur = np.zeros_like(line)
            for i in range(w * bpp):
                a = cur[i - bpp] if i >= bpp else 0
                b, c = prev[i], prev[i - bpp] if i >= bpp else 0
                if f == 1:
                    cur[i] = (line[i] + a) & 255
                elif f == 3:
                    cur[i] = (line[i] + (a + b) // 2) & 255
                else:
                    p = a + b - c
                    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                    cur[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        out[y] = cur
        prev = cur
    return out.reshape(h, w, bpp)[:, :, :3].astype(np.float64)


def blur(img, sigma=1.5, radius=5):
    x = np.arange(-radius, radius + 1)
    k = np.exp(-x * x / (2 * sigma * sigma))
    k /= k.sum()
    pad = np.pad(img, radius, mode="edge")
    rows = sum(k[i] * pad[:, i:i + img.shape[1]] for i in range(2 * radius + 1))
    return sum(k[i] * rows[i:i + img.shape[0], :] for i in range(2 * radius + 1))


def ssim(a_path, b_path):
    a, b = read_png(a_path), read_png(b_path)
    assert a.shape == b.shape, f"{a.shape} vs {b.shape}"
    mask = (np.abs(a - a[0, 0]).max(axis=2) > 8) | (np.abs(b - b[0, 0]).max(axis=2) > 8)
    la, lb = (a @ [0.2126, 0.7152, 0.0722]), (b @ [0.2126, 0.7152, 0.0722])
    c1, c2 = (0.01 * 255) ** 2, (0.03 * 255) ** 2
    ma, mb = blur(la), blur(lb)
    va, vb, cov = blur(la * la) - ma * ma, blur(lb * lb) - mb * mb, blur(la * lb) - ma * mb
    s = ((2 * ma * mb + c1) * (2 * cov + c2)) / ((ma * ma + mb * mb + c1) * (va + vb + c2))
    error = float(np.abs(la - lb)[mask].mean()) if mask.any() else 255.0
    return (float(s[mask].mean()) if mask.any() else 0.0), int(mask.sum()), error


if __name__ == "__main__":
    value, pixels, error = ssim(sys.argv[1], sys.argv[2])
    print(f"{value:.4f} {pixels} {error:.4f}")
