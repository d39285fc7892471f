"""pbpr.load and pbpr.PointCloud: clouds from files and from numpy arrays."""

import numpy as np
import pytest

import pbpr
from conftest import write_ply


def test_load_reads_a_generated_ply(sphere_ply, sphere_arrays):
    points, colors = sphere_arrays
    cloud = pbpr.load(sphere_ply)
    assert len(cloud) == len(points)
    # The file holds float32: the points come back to float32 precision, in order.
    np.testing.assert_allclose(cloud.points, points.astype(np.float32), rtol=0, atol=1e-6)
    np.testing.assert_array_equal(cloud.colors, colors)
    assert cloud.intensity is None
    lo, hi = cloud.bounds
    np.testing.assert_allclose(lo, points.min(0), atol=1e-6)
    np.testing.assert_allclose(hi, points.max(0), atol=1e-6)
    assert cloud.sampling_interval > 0


def test_load_takes_path_objects_lists_and_builtins(sphere_ply):
    import pathlib
    one = pbpr.load(pathlib.Path(sphere_ply))
    two = pbpr.load([sphere_ply, sphere_ply])  # merged: each file a scan
    assert len(two) == 2 * len(one)
    assert len(pbpr.load("builtin:scene")) > 100000


def test_pointcloud_from_arrays(sphere_arrays):
    points, colors = sphere_arrays
    intensity = np.linspace(0, 1, len(points))
    cloud = pbpr.PointCloud(points, colors, intensity)
    assert len(cloud) == len(points)
    np.testing.assert_allclose(cloud.points, points, atol=1e-6)
    np.testing.assert_array_equal(cloud.colors, colors)
    np.testing.assert_allclose(cloud.intensity, intensity, atol=1e-6)
    assert cloud.intensity.dtype == np.float32
    assert cloud.bounds.shape == (2, 3)
    assert cloud.sampling_interval > 0  # measured, as load() does
    # float32 points, no colours; a plain list works too.
    assert len(pbpr.PointCloud(points.astype(np.float32))) == len(points)
    assert pbpr.PointCloud(points.astype(np.float32)).colors is None
    assert len(pbpr.PointCloud([[0, 0, 0], [1, 0, 0], [0, 1, 0]])) == 3


def test_float64_points_keep_their_precision_far_from_zero(sphere_arrays):
    # Geo-referenced: 5 million units from 0, a unit-sized object. float32
    # there has a 0.5 step; the float64 origin keeps millimetres.
    points, _ = sphere_arrays
    offset = np.array([500000.0, 5000000.0, 300.0])
    cloud = pbpr.PointCloud(points + offset)
    assert max(abs(np.array(cloud.origin))) > 1e6
    np.testing.assert_allclose(cloud.points - offset, points, atol=1e-5)
    lo, hi = cloud.bounds
    np.testing.assert_allclose(lo - offset, points.min(0), atol=1e-5)


@pytest.mark.parametrize("points, what", [
    (np.zeros((10, 2)), "points: expected an N x 3 array, got shape (10, 2)"),
    (np.zeros(30), "points: expected an N x 3 array, got shape (30,)"),
    (np.zeros((0, 3)), "points: the array holds no point"),
    (np.zeros((4, 3), dtype=bool), "points: expected float32 or float64 values, got bool"),
    (np.array([[0, 0, 0], [np.nan, 0, 0]]), "points: point 1 is not finite"),
])
def test_bad_points_raise_value_error_naming_the_argument(points, what):
    with pytest.raises(ValueError) as e:
        pbpr.PointCloud(points)
    assert what in str(e.value)


def test_bad_colors_and_intensity_raise_value_error():
    points = np.zeros((5, 3))
    points[:, 0] = np.arange(5)
    with pytest.raises(ValueError, match=r"colors: expected an N x 3 array for 5 points, got shape \(4, 3\)"):
        pbpr.PointCloud(points, np.zeros((4, 3), np.uint8))
    with pytest.raises(ValueError, match="colors: expected uint8 RGB"):
        pbpr.PointCloud(points, np.zeros((5, 3), np.float32))
    with pytest.raises(ValueError, match=r"intensity: expected 5 values \(shape \(N,\)\), got shape \(5, 1\)"):
        pbpr.PointCloud(points, None, np.zeros((5, 1)))
    with pytest.raises(ValueError, match="intensity: expected numbers"):
        pbpr.PointCloud(points, intensity=np.array(["a"] * 5))


def test_a_ply_with_intensity(tmp_path, sphere_arrays):
    points, colors = sphere_arrays
    path = write_ply(tmp_path / "i.ply", points[:1000], None, np.arange(1000, dtype=np.float32))
    cloud = pbpr.load(path)
    assert cloud.colors is None
    np.testing.assert_array_equal(cloud.intensity, np.arange(1000, dtype=np.float32))
    assert "1000 points" in repr(cloud)
