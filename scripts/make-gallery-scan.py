#!/usr/bin/env python3
"""Writes a terrestrial scan of a known scene as a PTX file, for the gallery
(docs/gallery.md): a courtyard corner (two brick walls on a gravel ground
with a painted stripe, a ball, a column and a crate), z up, scanned from one
position over 100 x 62 degrees into a 360 x 240 grid, column by column, with
intensity from each surface's reflectance, the angle of incidence and the
range, 3 mm range noise, and `0 0 0` for rays that hit nothing. The scan is
stored in the scanner's frame and registered into the world by its 4 x 4
matrix (turned 30 degrees about z and moved), as Cyclone exports do.

    python3 scripts/make-gallery-scan.py build/gallery-scan.ptx

Deterministic (a fixed seed); pure Python, a few seconds.
"""
import math
import random
import sys

COLS, ROWS = 360, 240
AZ0, AZ1 = math.radians(-5.0), math.radians(95.0)
EL0, EL1 = math.radians(-38.0), math.radians(24.0)
SCANNER = (0.8, 0.6, 1.6)  # world position
TURN = math.radians(30.0)  # the scanner's frame: world turned by this about z
MAX_RANGE = 30.0


def brick(u, v):
    """Reflectance of a brick wall at wall coordinates (u along, v up)."""
    row = math.floor(v / 0.075)
    shift = 0.11 if row % 2 else 0.0
    in_row = v - row * 0.075
    in_brick = (u + shift) % 0.22
    mortar = in_row < 0.012 or in_brick < 0.012
    if mortar:
        return 0.35
    tone = (math.sin(row * 12.9898 + math.floor((u + shift) / 0.22) * 78.233) * 43758.5453) % 1.0
    return 0.55 + 0.25 * tone


def ground(x, y, rng):
    if abs(x - y * 0.15 - 3.2) < 0.06:  # a painted stripe
        return 0.95
    return 0.30 + 0.12 * rng.random()


def hit(o, d, rng):
    """Nearest hit of ray o + t d: (t, reflectance, normal) or None."""
    best = None

    def take(t, refl, n):
        nonlocal best
        if t > 1e-6 and t < MAX_RANGE and (best is None or t < best[0]):
            best = (t, refl, n)

    # Ground z = 0.
    if d[2] < -1e-9:
        t = -o[2] / d[2]
        x, y = o[0] + t * d[0], o[1] + t * d[1]
        if -4.0 < x < 8.0 and -4.0 < y < 8.0:
            take(t, ground(x, y, rng), (0.0, 0.0, 1.0))
    # Wall x = 8 (y -4..8) and wall y = 8 (x -4..8), 3.2 m high.
    for axis, other in ((0, 1), (1, 0)):
        if abs(d[axis]) > 1e-9:
            t = (8.0 - o[axis]) / d[axis]
            p = [o[k] + t * d[k] for k in range(3)]
            if -4.0 < p[other] < 8.0 and 0.0 <= p[2] < 3.2:
                n = [0.0, 0.0, 0.0]
                n[axis] = -1.0
                take(t, brick(p[other], p[2]), tuple(n))
    # A ball.
    c, r = (4.2, 3.0, 0.7), 0.7
    oc = [o[k] - c[k] for k in range(3)]
    b = sum(oc[k] * d[k] for k in range(3))
    disc = b * b - (sum(v * v for v in oc) - r * r)
    if disc > 0.0:
        t = -b - math.sqrt(disc)
        p = [o[k] + t * d[k] for k in range(3)]
        take(t, 0.85, tuple((p[k] - c[k]) / r for k in range(3)))
    # A column.
    cx, cy, cr = 5.6, 5.9, 0.3
    a = d[0] * d[0] + d[1] * d[1]
    if a > 1e-12:
        ox, oy = o[0] - cx, o[1] - cy
        bb = ox * d[0] + oy * d[1]
        disc = bb * bb - a * (ox * ox + oy * oy - cr * cr)
        if disc > 0.0:
            t = (-bb - math.sqrt(disc)) / a
            z = o[2] + t * d[2]
            if 0.0 <= z < 3.0:
                x, y = o[0] + t * d[0], o[1] + t * d[1]
                fluting = 0.6 + 0.15 * math.cos(12.0 * math.atan2(y - cy, x - cx))
                take(t, fluting, ((x - cx) / cr, (y - cy) / cr, 0.0))
    # A crate [2.2, 3.2] x [5.0, 6.0] x [0, 0.9]: slab test.
    lo, hi = (2.2, 5.0, 0.0), (3.2, 6.0, 0.9)
    t0, t1, axis_in = -1e30, 1e30, -1
    for k in range(3):
        if abs(d[k]) < 1e-12:
            if not lo[k] <= o[k] <= hi[k]:
                t0 = 1e30
            continue
        ta, tb = (lo[k] - o[k]) / d[k], (hi[k] - o[k]) / d[k]
        if ta > tb:
            ta, tb = tb, ta
        if ta > t0:
            t0, axis_in = ta, k
        t1 = min(t1, tb)
    if t0 <= t1 and axis_in >= 0:
        n = [0.0, 0.0, 0.0]
        n[axis_in] = -1.0 if d[axis_in] > 0 else 1.0
        p = [o[k] + t0 * d[k] for k in range(3)]
        planks = 0.5 + 0.2 * (math.floor((p[2] + p[0] + p[1]) / 0.15) % 2)
        take(t0, planks, tuple(n))
    return best


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: make-gallery-scan.py OUT.ptx")
    rng = random.Random(13)
    c, s = math.cos(TURN), math.sin(TURN)
    # world = R local + t, R the turn about z.
    R = ((c, -s, 0.0), (s, c, 0.0), (0.0, 0.0, 1.0))
    lines = [str(COLS), str(ROWS), "%.6f %.6f %.6f" % SCANNER]
    for k in range(3):  # the scanner's axes (world)
        lines.append("%.9f %.9f %.9f" % (R[0][k], R[1][k], R[2][k]))
    for k in range(3):  # the registration: its rows are the rotation's columns
        lines.append("%.9f %.9f %.9f 0" % (R[0][k], R[1][k], R[2][k]))
    lines.append("%.6f %.6f %.6f 1" % SCANNER)
    hits = 0
    for col in range(COLS):
        az = AZ0 + (AZ1 - AZ0) * col / (COLS - 1)
        for row in range(ROWS):
            el = EL1 - (EL1 - EL0) * row / (ROWS - 1)
            d = (math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el))
            h = hit(SCANNER, d, rng)
            if h is None:
                lines.append("0 0 0 0.5")
                continue
            t, refl, n = h
            incidence = abs(sum(n[k] * d[k] for k in range(3)))
            intensity = refl * (0.25 + 0.75 * incidence) / (1.0 + 0.004 * t * t)
            intensity = min(max(intensity + rng.gauss(0.0, 0.01), 0.0), 1.0)
            t += rng.gauss(0.0, 0.003)
            w = [SCANNER[k] + t * d[k] for k in range(3)]
            # The scanner's frame: local = R^T (world - t).
            v = [w[k] - SCANNER[k] for k in range(3)]
            local = [sum(R[i][k] * v[i] for i in range(3)) for k in range(3)]
            lines.append("%.5f %.5f %.5f %.4f" % (local[0], local[1], local[2], intensity))
            hits += 1
    with open(sys.argv[1], "w") as f:
        f.write("\n".join(lines) + "\n")
    print("%s: %d x %d cells, %d returns" % (sys.argv[1], COLS, ROWS, hits))


if __name__ == "__main__":
    main()
