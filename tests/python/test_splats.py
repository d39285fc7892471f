"""pbpr.load of Gaussian splat captures: a 3DGS PLY and a .splat written here
byte by byte, their Gaussians' colours, opacities, scales, rotations and
normals (the shortest axis) as the formulas of docs/input.md give them."""

import math
import struct

import numpy as np
import pbpr

C0 = 0.28209479177387814
# Properties in an order of their own (scale before f_dc, f_rest between).
NAMES = ["x", "y", "z", "scale_0", "scale_1", "scale_2", "f_rest_2", "f_dc_0", "f_dc_1",
         "f_dc_2", "rot_1", "rot_0", "f_rest_0", "rot_3", "rot_2", "opacity", "f_rest_1",
         "f_rest_3", "f_rest_4", "f_rest_5", "f_rest_6", "f_rest_7", "f_rest_8", "nx", "ny",
         "nz"]


def gaussians():
    out = []
    for i in range(40):
        a = 0.1 * i
        # A turn of `a` about y, its quaternion times 2.5: rot_0 is w.
        w, y = math.cos(a / 2), math.sin(a / 2)
        out.append({"x": i * 0.05, "y": (i % 5) * 0.1, "z": 1.0 + (i % 3) * 0.1,
                    "scale_0": math.log(0.02), "scale_1": math.log(0.03),
                    "scale_2": math.log(0.002), "f_dc_0": -1.5 + 0.1 * i, "f_dc_1": 0.3,
                    "f_dc_2": 2.5 - 0.1 * i, "rot_0": 2.5 * w, "rot_1": 0.0,
                    "rot_2": 2.5 * y, "rot_3": 0.0, "opacity": -4.0 + 0.2 * i})
    return out


def write_ply(path, gs):
    head = "ply\nformat binary_little_endian 1.0\nelement vertex %d\n" % len(gs)
    head += "".join("property float %s\n" % n for n in NAMES) + "end_header\n"
    body = b"".join(struct.pack("<%df" % len(NAMES), *[g.get(n, 0.0) for n in NAMES]) for g in gs)
    path.write_bytes(head.encode() + body)


def test_a_3dgs_ply_loads_as_gaussians(tmp_path):
    gs = gaussians()
    path = tmp_path / "capture.ply"
    write_ply(path, gs)
    cloud = pbpr.load(str(path))
    assert len(cloud.points) == len(gs)
    f = lambda n: np.array([g[n] for g in gs], dtype=np.float32).astype(np.float64)
    want = np.stack([np.round(255 * np.clip(0.5 + C0 * f("f_dc_%d" % k), 0, 1)) for k in range(3)], 1)
    assert np.array_equal(cloud.colors.astype(np.float64), want)
    assert np.allclose(cloud.opacities, 1 / (1 + np.exp(-f("opacity"))), atol=1e-6)
    scales = np.stack([np.exp(f("scale_%d" % k)) for k in range(3)], 1)
    assert np.allclose(cloud.splat_scales, scales, rtol=1e-6)
    q = np.stack([f("rot_%d" % k) for k in range(4)], 1)
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    assert np.allclose(cloud.splat_rotations, q, atol=1e-6)
    # The shortest axis is the third: z turned by `a` about y.
    a = 0.1 * np.arange(len(gs))
    axis = np.stack([np.sin(a), np.zeros_like(a), np.cos(a)], 1)
    assert np.allclose(np.abs(np.sum(cloud.normals * axis, 1)), 1.0, atol=1e-5)
    assert "Gaussian splats" in repr(cloud)


def test_a_splat_file_loads_as_gaussians(tmp_path):
    path = tmp_path / "capture.splat"
    records = []
    for i in range(20):
        records.append(struct.pack("<6f4B4B", i * 0.1, 0.0, 1.0, 0.01, 0.02, 0.001,
                                   10 * i, 200, 30, 12 * i, 255, 128, 128, 128))
    path.write_bytes(b"".join(records))
    cloud = pbpr.load(str(path))
    assert cloud.colors[5].tolist() == [50, 200, 30]
    assert abs(cloud.opacities[5] - 60 / 255) < 1e-6
    assert np.allclose(cloud.splat_scales[0], [0.01, 0.02, 0.001])
    # Bytes 255 128 128 128: w near 1, and x, y, z in [0, 1/128), read at
    # the bins' middles: the shortest axis 0.64 degrees from z.
    assert np.all(np.abs(cloud.normals[:, 2]) > math.cos(math.radians(0.7)))


def test_plain_points_have_no_gaussians(tmp_path):
    path = tmp_path / "plain.ply"
    head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    head += "property float z\nproperty float nx\nproperty float ny\nproperty float nz\nend_header\n"
    path.write_text(head + "0 0 0 0 0 0\n1 0 0 0 0 0\n0 1 0 0 0 0\n")
    cloud = pbpr.load(str(path))
    assert cloud.opacities is None and cloud.splat_scales is None
    assert cloud.splat_rotations is None
    assert cloud.normals is None, "all-zero normals are none"
