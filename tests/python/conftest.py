"""Fixtures of the Python bindings' tests (run by ctest as `python`, with
PYTHONPATH=build/python and PBPR_BATCH naming pbpr-batch; files only under
pytest's --basetemp, in the build tree)."""

import os
import threading
import time

import numpy as np
import pytest

import pbpr


def bumpy_sphere(n=30000, seed=3):
    """A sphere with bumps, coloured by position: N x 3 float64, N x 3 uint8."""
    i = np.arange(n) + 0.5
    phi = np.arccos(1.0 - 2.0 * i / n)
    theta = np.pi * (1.0 + 5.0 ** 0.5) * i
    d = np.stack([np.cos(theta) * np.sin(phi), np.sin(theta) * np.sin(phi), np.cos(phi)], 1)
    r = 1.0 + 0.08 * np.sin(5 * phi) * np.cos(3 * theta)
    rng = np.random.default_rng(seed)
    points = d * r[:, None] + rng.normal(scale=0.002, size=(n, 3))
    colors = np.clip((d * 0.5 + 0.5) * 255, 0, 255).astype(np.uint8)
    return points, colors


def count_during(work):
    """Runs work() while a Python thread counts as fast as it can: (the
    seconds work took, the counts made meanwhile). A call that holds the GIL
    leaves the counter standing still (give or take one switch interval, 5
    ms, at either end)."""
    count = [0]
    stop = threading.Event()

    def counter():
        while not stop.is_set():
            count[0] += 1

    thread = threading.Thread(target=counter)
    thread.start()
    try:
        time.sleep(0.05)
        before = count[0]
        start = time.perf_counter()
        work()
        seconds = time.perf_counter() - start
        during = count[0] - before
    finally:
        stop.set()
        thread.join()
    return seconds, during


def write_ply(path, points, colors=None, intensity=None):
    """A binary little-endian PLY file of float x y z [uchar rgb] [float intensity]."""
    n = len(points)
    header = ["ply", "format binary_little_endian 1.0", f"element vertex {n}",
              "property float x", "property float y", "property float z"]
    fields = [("x", "<f4"), ("y", "<f4"), ("z", "<f4")]
    if colors is not None:
        header += ["property uchar red", "property uchar green", "property uchar blue"]
        fields += [("r", "u1"), ("g", "u1"), ("b", "u1")]
    if intensity is not None:
        header += ["property float intensity"]
        fields += [("i", "<f4")]
    header.append("end_header")
    rows = np.zeros(n, dtype=fields)
    rows["x"], rows["y"], rows["z"] = points[:, 0], points[:, 1], points[:, 2]
    if colors is not None:
        rows["r"], rows["g"], rows["b"] = colors[:, 0], colors[:, 1], colors[:, 2]
    if intensity is not None:
        rows["i"] = intensity
    with open(path, "wb") as f:
        f.write(("\n".join(header) + "\n").encode("ascii"))
        f.write(rows.tobytes())
    return str(path)


@pytest.fixture(scope="session")
def sphere_arrays():
    return bumpy_sphere()


@pytest.fixture(scope="session")
def sphere_ply(tmp_path_factory, sphere_arrays):
    points, colors = sphere_arrays
    return write_ply(tmp_path_factory.mktemp("ply") / "sphere.ply", points, colors)


@pytest.fixture(scope="session")
def renderer(sphere_ply):
    """One renderer for the session (a context costs time), the sphere set."""
    r = pbpr.Renderer()
    r.set_point_cloud(pbpr.load(sphere_ply))
    return r


@pytest.fixture(scope="session")
def batch():
    exe = os.environ.get("PBPR_BATCH")
    if not exe or not os.path.exists(exe):
        pytest.skip("PBPR_BATCH does not name pbpr-batch (ctest sets it)")
    return exe


def pytest_report_header(config):
    r = pbpr.Renderer()
    info = r.gl_info
    r.close()
    return f"pbpr {pbpr.__version__}: {info['backend']}, {info['renderer']}, {info['version']}"


