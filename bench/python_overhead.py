#!/usr/bin/env python3
"""What a frame costs from Python next to C++ (docs/python.md).

Renders a turn of INPUT (default builtin:scene) the way pbpr-bench's
painterly row does (the turntable at elevation 0, s = 2.72, 3 warm-up
frames, 512 x 512) and prints, as medians over the frames: the wall time of
Renderer.render() in Python, the library's own time for the frame
(last_stats["total_ms"]) and their difference, Python's overhead. With
--bench PBPR_BENCH it also runs pbpr-bench on the same input and prints its
painterly row (C++, with glFinish between passes: its per-pass profile).

    PYTHONPATH=build/python python3 bench/python_overhead.py [--frames 20] [--bench build/bench/pbpr-bench]
"""

import argparse
import json
import statistics
import subprocess
import sys
import time

import pbpr


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("input", nargs="?", default="builtin:scene")
    p.add_argument("--frames", type=int, default=20)
    p.add_argument("--warmup", type=int, default=3)
    p.add_argument("--width", type=int, default=512)
    p.add_argument("--height", type=int, default=512)
    p.add_argument("--effect", default="painterly", choices=["painterly", "normal"])
    p.add_argument("--s", type=float, default=2.72, help="buffer ratio, as pbpr-bench's --s")
    p.add_argument("--backend", default=None)
    p.add_argument("--bench", help="pbpr-bench to run for the C++ row")
    p.add_argument("--json", action="store_true")
    a = p.parse_args()

    renderer = pbpr.Renderer(a.backend)
    renderer.set_point_cloud(pbpr.load(a.input))
    aspect = a.width / a.height
    keys = {"eibpr.buffer_ratio": a.s}

    def frame(i):
        camera = renderer.turntable_camera(360.0 * i / a.frames, aspect, elevation=0.0)
        start = time.perf_counter()
        renderer.render(camera, a.width, a.height, effect=a.effect, overrides=keys)
        return 1000.0 * (time.perf_counter() - start), renderer.last_stats["total_ms"]

    for _ in range(a.warmup):
        frame(0)
    walls, insides = zip(*(frame(i) for i in range(a.frames)))
    overheads = [w - t for w, t in zip(walls, insides)]
    result = {
        "input": a.input, "frames": a.frames, "size": [a.width, a.height], "effect": a.effect,
        "backend": renderer.backend, "renderer": renderer.gl_info["renderer"],
        "python_wall_ms": round(statistics.median(walls), 2),
        "library_frame_ms": round(statistics.median(insides), 2),
        "python_overhead_ms": round(statistics.median(overheads), 2),
    }
    if a.bench:
        out = subprocess.run([a.bench, "--no-data", "--frames", str(a.frames), "--warmup",
                              str(a.warmup), "--coherence-frames", "0", "--width", str(a.width),
                              "--height", str(a.height), "--s", str(a.s), "--json"]
                             + ([] if a.input == "builtin:scene" else [a.input])
                             + (["--backend", a.backend] if a.backend else []),
                             check=True, capture_output=True, text=True).stdout
        rows = [r for r in json.loads(out)["rows"]
                if r.get("effect") == a.effect and r.get("surface") == "hybrid"
                and r.get("model") == a.input]
        result["cpp_bench_rows_ms"] = {r["point_path"]: r["median_ms"] for r in rows}
    if a.json:
        print(json.dumps(result, indent=2))
        return
    print(f"{a.input}, {a.frames} frames {a.width} x {a.height} {a.effect}, "
          f"{result['backend']} ({result['renderer']}), medians:")
    print(f"  Python render() wall     {result['python_wall_ms']:8.2f} ms")
    print(f"  inside the library       {result['library_frame_ms']:8.2f} ms (last_stats total_ms)")
    print(f"  Python's overhead        {result['python_overhead_ms']:8.2f} ms a frame")
    for path, ms in result.get("cpp_bench_rows_ms", {}).items():
        print(f"  pbpr-bench ({path} path) {ms:8.2f} ms (C++, glFinish between passes)")


if __name__ == "__main__":
    sys.exit(main())
