#!/usr/bin/env python3
"""Writes an airborne LiDAR tile of a made-up landscape as a LAS 1.2 file
(point format 1), for the gallery (docs/gallery.md): 480 m x 480 m of UTM
coordinates (zone 10, x 500 km, y 4,500 km, centimetre scale), one point
about every 1.2 m, the first surface a plane sees: hills (class 2, ground),
a river (9, water), a road (11), houses (6, building), trees (5, high
vegetation) and shrubs (3, low vegetation), each with the intensity a
near-infrared scanner would give it (water dark, roofs and road bright,
vegetation in between) and a little noise.

    python3 scripts/make-gallery-terrain.py build/gallery-terrain.las

Deterministic (a fixed seed); pure Python, about ten seconds.
"""
import math
import random
import struct
import sys

SIZE, STEP = 480.0, 1.2
ORIGIN = (500000.0, 4500000.0, 0.0)
SCALE = 0.01


def hills(x, y):
    return (120.0 + 9.0 * math.sin(x / 70.0) * math.cos(y / 90.0) + 5.0 * math.sin((x + 2 * y) / 45.0)
            + 0.012 * y)


def river_centre(y):
    return 130.0 + 35.0 * math.sin(y / 80.0)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: make-gallery-terrain.py OUT.las")
    rng = random.Random(7)
    houses = []
    for k in range(14):
        cx, cy = rng.uniform(230, 450), rng.uniform(30, 450)
        if abs(cx - 300.0) < 18 or any(abs(cx - h[0]) < 26 and abs(cy - h[1]) < 26 for h in houses):
            continue
        houses.append((cx, cy, rng.uniform(7, 11), rng.uniform(6, 9), rng.uniform(6.0, 9.0)))
    trees = [(rng.uniform(0, SIZE), rng.uniform(0, SIZE), rng.uniform(3.0, 6.5), rng.uniform(9, 18))
             for _ in range(420)]
    grid = {}  # the trees by 20 m cell, for a quick lookup
    for t in trees:
        grid.setdefault((int(t[0] // 20), int(t[1] // 20)), []).append(t)

    records = []
    n = int(SIZE / STEP)
    for j in range(n):
        for i in range(n):
            x = (i + rng.random()) * STEP
            y = (j + rng.random()) * STEP
            z = hills(x, y)
            cls, refl = 2, 0.45 + 0.1 * rng.random()
            water = abs(x - river_centre(y)) < 9.0
            if water:
                z, cls, refl = 112.0 + 0.02 * y, 9, 0.05 + 0.03 * rng.random()
            elif abs(x - 300.0) < 4.0:
                cls, refl = 11, 0.8 + 0.05 * rng.random()
            elif abs(x - river_centre(y)) < 13.0:
                z -= 2.0 * (13.0 - abs(x - river_centre(y))) / 4.0  # the bank
            for cx, cy, hw, hd, hh in houses:
                if abs(x - cx) < hw and abs(y - cy) < hd:
                    ridge = hh + 2.5 * (1.0 - abs(y - cy) / hd)  # a pitched roof
                    z, cls, refl = hills(cx, cy) + ridge, 6, 0.7 + 0.1 * rng.random()
            if cls in (2, 11):
                top = None
                for t in grid.get((int(x // 20), int(y // 20)), []) + [
                        t for dx in (-1, 0, 1) for dy in (-1, 0, 1) if dx or dy
                        for t in grid.get((int(x // 20) + dx, int(y // 20) + dy), [])]:
                    d2 = (x - t[0]) ** 2 + (y - t[1]) ** 2
                    if d2 < t[2] * t[2]:
                        h = t[3] * math.sqrt(1.0 - d2 / (t[2] * t[2]))
                        if top is None or h > top:
                            top = h
                if top is not None and top > 1.0:
                    z += top
                    cls = 5 if top > 3.0 else 3
                    refl = 0.3 + 0.25 * rng.random()
            z += rng.gauss(0.0, 0.03)
            intensity = int(max(0.0, min(1.0, refl + rng.gauss(0.0, 0.02))) * 60000)
            records.append((x, y, z, intensity, cls))

    xs = [ORIGIN[0] + r[0] for r in records]
    ys = [ORIGIN[1] + r[1] for r in records]
    zs = [r[2] for r in records]
    header = bytearray()
    header += b"LASF" + struct.pack("<HH", 0, 0) + bytes(16)
    header += struct.pack("<BB", 1, 2)
    header += b"libpbpr gallery".ljust(32, b"\0") + b"make-gallery-terrain.py".ljust(32, b"\0")
    header += struct.pack("<HHHIIBHI", 1, 2026, 227, 227, 0, 1, 28, len(records))
    header += struct.pack("<5I", len(records), 0, 0, 0, 0)
    header += struct.pack("<3d", SCALE, SCALE, SCALE) + struct.pack("<3d", *ORIGIN)
    header += struct.pack("<6d", max(xs), min(xs), max(ys), min(ys), max(zs), min(zs))
    assert len(header) == 227
    body = bytearray()
    for k, (x, y, z, intensity, cls) in enumerate(records):
        body += struct.pack("<iiiHBBbBHd", round(x / SCALE), round(y / SCALE), round(z / SCALE),
                            intensity, 0x09, cls, 0, 0, 1, 1000.0 + k * 1e-4)
    with open(sys.argv[1], "wb") as f:
        f.write(header + body)
    counts = {}
    for r in records:
        counts[r[4]] = counts.get(r[4], 0) + 1
    print("%s: %d points; classes %s" % (sys.argv[1], len(records), dict(sorted(counts.items()))))


if __name__ == "__main__":
    main()
