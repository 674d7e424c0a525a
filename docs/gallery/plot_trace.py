#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Energy-per-sweep plot of a meshmrf report, as a PNG, with the standard library only.

    plot_trace.py REPORT.json OUT.png [WIDTH HEIGHT]

Reads energy.trace (U after each sweep) and energy.kmeans from the report and draws
U against the sweep number: a polyline, the k-means energy as a dashed line, and the
axes with numbered ticks (a 3x5 pixel font, scaled). Written for docs/gallery.md.
"""
import json
import math
import struct
import sys
import zlib

FONT = {  # 3x5 glyphs, rows top to bottom, bits left to right
    "0": ["111", "101", "101", "101", "111"], "1": ["010", "110", "010", "010", "111"],
    "2": ["111", "001", "111", "100", "111"], "3": ["111", "001", "111", "001", "111"],
    "4": ["101", "101", "111", "001", "001"], "5": ["111", "100", "111", "001", "111"],
    "6": ["111", "100", "111", "101", "111"], "7": ["111", "001", "010", "010", "010"],
    "8": ["111", "101", "111", "101", "111"], "9": ["111", "101", "111", "001", "111"],
    "-": ["000", "000", "111", "000", "000"], ".": ["000", "000", "000", "000", "010"],
    "e": ["000", "111", "111", "100", "111"], "+": ["000", "010", "111", "010", "000"],
    " ": ["000", "000", "000", "000", "000"],
}


class Canvas:
    def __init__(self, w, h):
        self.w, self.h = w, h
        self.px = bytearray(b"\xff" * (w * h * 3))

    def set(self, x, y, rgb):
        if 0 <= x < self.w and 0 <= y < self.h:
            i = (y * self.w + x) * 3
            self.px[i:i + 3] = bytes(rgb)

    def line(self, x0, y0, x1, y1, rgb, width=1, dash=0):
        steps = max(abs(x1 - x0), abs(y1 - y0), 1)
        for k in range(int(steps) + 1):
            if dash and (k // dash) % 2:
                continue
            x = round(x0 + (x1 - x0) * k / steps)
            y = round(y0 + (y1 - y0) * k / steps)
            for dx in range(-(width // 2), width - width // 2):
                for dy in range(-(width // 2), width - width // 2):
                    self.set(x + dx, y + dy, rgb)

    def text(self, x, y, s, scale=2, rgb=(0, 0, 0)):
        for ch in s:
            glyph = FONT.get(ch, FONT[" "])
            for r, row in enumerate(glyph):
                for c, bit in enumerate(row):
                    if bit == "1":
                        for a in range(scale):
                            for b in range(scale):
                                self.set(x + c * scale + a, y + r * scale + b, rgb)
            x += 4 * scale

    def png(self):
        raw = b"".join(b"\x00" + bytes(self.px[y * self.w * 3:(y + 1) * self.w * 3]) for y in range(self.h))
        def chunk(kind, data):
            c = struct.pack(">I", len(data)) + kind + data
            return c + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
        return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", self.w, self.h, 8, 2, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def nice_ticks(lo, hi, count=5):
    span = hi - lo if hi > lo else 1.0
    step = 10 ** math.floor(math.log10(span / count))
    for m in (1, 2, 5, 10):
        if span / (step * m) <= count:
            step *= m
            break
    first = math.ceil(lo / step) * step
    return [first + i * step for i in range(int((hi - first) / step) + 1)]


def label(v):
    return ("%d" % v) if abs(v) >= 1 or v == 0 else ("%.2g" % v)


def main():
    if len(sys.argv) not in (3, 5):
        sys.exit(__doc__)
    report = json.load(open(sys.argv[1]))
    trace = report["energy"]["trace"]
    kmeans = report["energy"].get("kmeans")
    if not trace:
        sys.exit("%s: energy.trace is empty" % sys.argv[1])
    w, h = (int(sys.argv[3]), int(sys.argv[4])) if len(sys.argv) == 5 else (800, 480)
    left, right, top, bottom = 110, 20, 20, 50
    values = trace + ([kmeans] if kmeans is not None else [])
    lo, hi = min(values), max(values)
    pad = 0.05 * (hi - lo if hi > lo else 1.0)
    lo, hi = lo - pad, hi + pad
    n = len(trace)
    def px(i):  # sweep i = 1..n
        return left + (w - left - right) * ((i - 1) / max(n - 1, 1))
    def py(u):
        return top + (h - top - bottom) * (hi - u) / (hi - lo)
    cv = Canvas(w, h)
    cv.line(left, top, left, h - bottom, (0, 0, 0))
    cv.line(left, h - bottom, w - right, h - bottom, (0, 0, 0))
    for t in nice_ticks(lo, hi):
        y = round(py(t))
        cv.line(left - 5, y, left, y, (0, 0, 0))
        cv.line(left + 1, y, w - right, y, (225, 225, 225))
        s = label(t)
        cv.text(left - 10 - 8 * len(s), y - 5, s)
    for t in nice_ticks(1, n):
        x = round(px(t))
        cv.line(x, h - bottom, x, h - bottom + 5, (0, 0, 0))
        s = label(t)
        cv.text(x - 4 * len(s), h - bottom + 12, s)
    if kmeans is not None:
        cv.line(left, round(py(kmeans)), w - right, round(py(kmeans)), (213, 94, 0), 2, dash=6)
    for i in range(1, n):
        cv.line(round(px(i)), round(py(trace[i - 1])), round(px(i + 1)), round(py(trace[i])), (0, 114, 178), 2)
    with open(sys.argv[2] + ".tmp", "wb") as f:
        f.write(cv.png())
    import os
    os.replace(sys.argv[2] + ".tmp", sys.argv[2])


if __name__ == "__main__":
    main()
