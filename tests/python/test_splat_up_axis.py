"""A Gaussian splat capture from Python: Renderer.up_axis found from its
Gaussians (y down, as captures are), the default camera and the turntable
upright, and up_axis set by hand."""

import math
import struct

import pbpr
import pytest

NAMES = ["x", "y", "z", "f_dc_0", "f_dc_1", "f_dc_2", "opacity", "scale_0", "scale_1",
         "scale_2", "rot_0", "rot_1", "rot_2", "rot_3"]


def capture(path):
    """A floor of flat Gaussians at y = 0.5 (their thin axis along y) and a
    ball of them above it (smaller y), in a capture's frame."""
    gs = []
    for i in range(40):
        for j in range(40):
            # thin along y: scale_1 small; the identity rotation
            gs.append([i * 0.05 - 1.0, 0.5, j * 0.05 + 3.0, 0.5, 0.5, 0.5, 4.0,
                       math.log(0.03), math.log(0.002), math.log(0.03), 1.0, 0.0, 0.0, 0.0])
    for k in range(600):
        z = 1.0 - 2.0 * (k + 0.5) / 600
        r, a = math.sqrt(1.0 - z * z), 2.39996323 * k
        n = (r * math.cos(a), r * math.sin(a), z)
        # thin along x, turned so that x is the normal: a rotation taking x to n
        axis = (0.0, -n[2], n[1])
        s = math.sqrt(axis[1] ** 2 + axis[2] ** 2)
        angle = math.acos(max(-1.0, min(1.0, n[0])))
        q = (1.0, 0.0, 0.0, 0.0) if s < 1e-9 else (
            math.cos(angle / 2), 0.0, math.sin(angle / 2) * axis[1] / s,
            math.sin(angle / 2) * axis[2] / s)
        gs.append([0.3 * n[0], 0.2 + 0.3 * n[1], 4.0 + 0.3 * n[2], 2.0, -1.0, -1.0, 4.0,
                   math.log(0.001), math.log(0.02), math.log(0.02), *q])
    head = "ply\nformat binary_little_endian 1.0\nelement vertex %d\n" % len(gs)
    head += "".join("property float %s\n" % n for n in NAMES) + "end_header\n"
    body = b"".join(struct.pack("<%df" % len(NAMES), *g) for g in gs)
    path.write_bytes(head.encode() + body)
    return str(path)


def test_a_capture_is_shown_y_down(tmp_path):
    r = pbpr.Renderer()
    r.set_point_cloud(pbpr.load(capture(tmp_path / "capture.ply")))
    assert r.up_axis == "-y"
    assert r.default_camera().up[1] == pytest.approx(-1.0)
    assert r.turntable_camera(0.0).up[1] == pytest.approx(-1.0)
    r.up_axis = "+z"
    assert r.up_axis == "+z"
    assert r.default_camera().up[2] == pytest.approx(1.0)
    r.up_axis = "auto"
    assert r.up_axis == "-y"
    with pytest.raises(ValueError):
        r.up_axis = "sideways"


def test_other_clouds_stay_y_up():
    r = pbpr.Renderer()
    r.set_point_cloud(pbpr.load("builtin:sphere"))
    assert r.up_axis == "+y"
    assert r.turntable_camera(0.0).up[1] == pytest.approx(1.0)
