#!/usr/bin/env python3
"""Paints the two built-in palette exemplars (docs/styles.md, palettes) from
nothing but this script: small compositions of seeded brush dabs, written
as plain-text PPM files (P3), which the library embeds as it embeds the
style presets, and as PNG files four times larger for the docs.

    python3 scripts/make-palette-exemplars.py assets/palettes docs/gallery

- nocturne: a harbour at night in the manner of Whistler's nocturnes, blue
  green sky and water, a dark shore, a few warm lights and their
  reflections.
- harvest: a wheat field under a summer sky in the manner of van Gogh's
  fields: ultramarine and white sky, ochre and chrome-yellow wheat, a
  green band, dark cypresses, poppies.

Deterministic (a fixed seed); pure Python, about a second.
"""
import math
import os
import random
import struct
import sys
import zlib

W, H = 96, 64


def clamp(v):
    return max(0, min(255, int(round(v))))


def mix(a, b, t):
    return tuple(a[i] + (b[i] - a[i]) * t for i in range(3))


def jitter(rng, c, amount):
    return tuple(clamp(v + rng.uniform(-amount, amount)) for v in c)


def dab(img, rng, cx, cy, length, width, angle, colour):
    """An oriented rectangular dab with soft ends, blended 85 % over the image."""
    ca, sa = math.cos(angle), math.sin(angle)
    r = int(max(length, width)) + 1
    for y in range(int(cy) - r, int(cy) + r + 1):
        for x in range(int(cx) - r, int(cx) + r + 1):
            if not (0 <= x < W and 0 <= y < H):
                continue
            u = (x - cx) * ca + (y - cy) * sa
            v = -(x - cx) * sa + (y - cy) * ca
            if abs(u) <= length / 2 and abs(v) <= width / 2:
                img[y][x] = mix(img[y][x], colour, 0.85)


def nocturne(rng):
    sky_top, sky_low = (24, 42, 58), (70, 104, 112)
    water_top, water_low = (38, 62, 74), (14, 26, 34)
    img = []
    for y in range(H):
        t = y / (H - 1)
        row_colour = mix(sky_top, sky_low, t / 0.55) if t < 0.55 else mix(water_top, water_low, (t - 0.55) / 0.45)
        img.append([row_colour] * W)
    for _ in range(900):  # long horizontal washes
        x, y = rng.uniform(0, W), rng.uniform(0, H)
        base = img[int(y)][int(x)]
        dab(img, rng, x, y, rng.uniform(6, 16), rng.uniform(1, 2), rng.uniform(-0.08, 0.08), jitter(rng, base, 10))
    for x in range(W):  # the far shore, a dark band at the horizon
        top = 0.50 * H + 2.5 * math.sin(x / 9.0) + 1.5 * math.sin(x / 3.7)
        for y in range(int(top), int(0.57 * H)):
            img[y][x] = jitter(rng, (20, 30, 38), 4)
    for _ in range(7):  # lights on the shore and their reflections
        x, y = rng.uniform(8, W - 8), rng.uniform(0.50 * H, 0.55 * H)
        light = jitter(rng, (226, 178, 84), 14)
        dab(img, rng, x, y, 2, 2, 0, light)
        for k in range(6):
            dab(img, rng, x + rng.uniform(-1, 1), 0.6 * H + 3 * k, rng.uniform(2, 4), 1, 0,
                mix(light, img[min(H - 1, int(0.6 * H + 3 * k))][int(x)], 0.3 + 0.1 * k))
    for _ in range(60):  # a moon glow in the sky
        x, y = 70 + rng.gauss(0, 4), 12 + rng.gauss(0, 3)
        dab(img, rng, x, y, 3, 2, rng.uniform(0, 3), jitter(rng, (150, 170, 160), 12))
    return img


def harvest(rng):
    img = [[(0, 0, 0)] * W for _ in range(H)]
    for y in range(H):
        t = y / (H - 1)
        c = mix((48, 84, 168), (120, 160, 210), t / 0.4) if t < 0.4 else mix((214, 170, 52), (176, 118, 40), (t - 0.4) / 0.6)
        img[y] = [c] * W
    for _ in range(500):  # sky: swirling ultramarine and white
        x, y = rng.uniform(0, W), rng.uniform(0, 0.4 * H)
        c = (238, 238, 226) if rng.random() < 0.25 else jitter(rng, img[int(y)][int(x)], 22)
        dab(img, rng, x, y, rng.uniform(3, 6), 1.5, math.sin(x / 8.0) * 0.8, c)
    for y in range(int(0.38 * H), int(0.44 * H)):  # the green band at the horizon
        for x in range(W):
            img[y][x] = jitter(rng, (86, 120, 58), 12)
    for _ in range(1400):  # wheat: upright ochre and yellow strokes
        x, y = rng.uniform(0, W), rng.uniform(0.44 * H, H)
        c = jitter(rng, rng.choice([(226, 184, 58), (204, 146, 44), (236, 206, 96), (168, 110, 36)]), 14)
        dab(img, rng, x, y, rng.uniform(3, 6), 1.2, math.pi / 2 + rng.uniform(-0.4, 0.4), c)
    for cx in (14, 19):  # cypresses
        for _ in range(160):
            y = rng.uniform(0.12 * H, 0.6 * H)
            half = 3.5 * (y - 0.12 * H) / (0.48 * H) + 0.5
            dab(img, rng, cx + rng.uniform(-half, half), y, 3, 1.2, math.pi / 2 + rng.uniform(-0.5, 0.5),
                jitter(rng, (24, 52, 34), 10))
    for _ in range(40):  # poppies
        dab(img, rng, rng.uniform(0, W), rng.uniform(0.7 * H, H), 2, 2, 0, jitter(rng, (196, 48, 30), 16))
    return img


def write_ppm(path, img):
    with open(path, "w") as out:
        out.write("P3\n# %s: scripts/make-palette-exemplars.py\n%d %d\n255\n" % (os.path.basename(path), W, H))
        for row in img:
            out.write(" ".join("%d %d %d" % tuple(clamp(v) for v in p) for p in row) + "\n")


def write_png(path, img, scale):
    raw = b""
    for row in img:
        line = b"".join(bytes(clamp(v) for v in p) * scale for p in row)
        raw += (b"\0" + line) * scale

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", W * scale, H * scale, 8, 2, 0, 0, 0)
    with open(path, "wb") as out:
        out.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 9))
                  + chunk(b"IEND", b""))


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: make-palette-exemplars.py ASSET_DIR DOCS_DIR")
    for name, paint, seed in (("nocturne", nocturne, 1871), ("harvest", harvest, 1889)):
        img = paint(random.Random(seed))
        write_ppm(os.path.join(sys.argv[1], name + ".ppm"), img)
        write_png(os.path.join(sys.argv[2], "palette-exemplar-" + name + ".png"), img, 4)


if __name__ == "__main__":
    main()
