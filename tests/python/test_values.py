"""Values of the caller's arrays that the library checks: a float64
coordinate beyond float32 (its message says it overflows 32-bit positions),
and NaN intensities (no value: drawn in the material colour, not as the
colour map's minimum)."""

import numpy as np
import pytest

import pbpr


def test_a_coordinate_beyond_float32_says_it_overflows():
    points = np.array([[0.0, 0.0, 0.0], [1e300, 0.0, 0.0], [0.0, 1.0, 0.0]])
    with pytest.raises(ValueError, match=r"point 1 \(1e\+300, 0, 0\) overflows 32-bit positions"):
        pbpr.PointCloud(points)


def _square(n=120):
    """n x n points on z = 0 in [-0.5, 0.5]^2, the left half's intensity NaN."""
    u = (np.arange(n) + 0.5) / n - 0.5
    x, y = np.meshgrid(u, u)
    points = np.stack([x.ravel(), y.ravel(), np.zeros(n * n)], 1)
    intensity = np.where(points[:, 0] < 0, np.nan, (np.arange(n * n) % 7).astype(float))
    return points, intensity


def test_nan_intensities_are_drawn_in_the_material_colour():
    points, intensity = _square()
    with pytest.warns(UserWarning, match="7200 of the 14400 points have a NaN intensity"):
        cloud = pbpr.PointCloud(points, intensity=intensity)
    assert np.isnan(cloud.intensity[0])  # kept as given: missing, not 0
    r = pbpr.Renderer()
    r.set_point_cloud(cloud)
    w = h = 120
    # Flat light: the image shows the albedo.
    flat = {"eibpr.color": "intensity", "eibpr.ambient": 1.0, "eibpr.diffuse": 0.0,
            "eibpr.specular": 0.0, "eibpr.material_color": [0.2, 0.6, 0.4]}
    image = r.render(r.default_camera(w / h), w, h, effect="normal", overrides=flat)
    left = image[h // 2 - 4:h // 2 + 5, w // 4 - 4:w // 4 + 5].reshape(-1, 3).mean(0)
    np.testing.assert_allclose(left, [51, 153, 102], atol=3)
    right = image[h // 2 - 4:h // 2 + 5, 3 * w // 4 - 4:3 * w // 4 + 5].reshape(-1, 3)
    assert np.abs(right.mean(0) - [51, 153, 102]).max() > 20  # the map's colours


def test_a_nan_intensity_in_a_file_is_one_warning_and_an_error_under_strict(tmp_path):
    path = tmp_path / "nan.ptx"
    path.write_text("2\n2\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"
                    "1 1 1 nan\n1 2 1 0.25\n1 1 2 0.5\n2 2 2 1\n")
    with pytest.warns(UserWarning, match="1 of its 4 points have a NaN intensity"):
        cloud = pbpr.load(str(path))
    assert len(cloud) == 4 and np.isnan(cloud.intensity[0])
    with pytest.raises(RuntimeError, match="NaN intensity.*strict"):
        pbpr.load(str(path), strict=True)
