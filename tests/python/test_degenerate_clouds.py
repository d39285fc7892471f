"""Clouds at the extremes of size and shape: default_camera() gives a camera
that render() and turntable() accept, and the image shows the object as it
shows at any other scale; a cloud of fewer points than a surface needs is
refused naming it; equal colour values are refused."""

import numpy as np
import pytest

import pbpr

from conftest import bumpy_sphere


W, H = 64, 64


@pytest.fixture(scope="module")
def sphere():
    points, _ = bumpy_sphere(n=6000)
    return points


@pytest.fixture(scope="module")
def renderer():
    r = pbpr.Renderer()
    yield r
    r.close()


def render_default(renderer, points, effect="normal"):
    renderer.set_point_cloud(pbpr.PointCloud(points))
    return renderer.render(renderer.default_camera(W / H), W, H, effect=effect)


def drawn_fraction(image):
    """The pixels unlike the top-left corner's colour (the background)."""
    corner = image[0, 0].astype(int)
    return (np.abs(image.astype(int) - corner).max(axis=2) > 8).mean()


@pytest.mark.parametrize("scale, offset", [
    (1e-8, (0.0, 0.0, 0.0)),  # radius 1e-8: the camera stayed 3.2e-6 away, a blank image
    (1e-8, (1.0, 2.0, 3.0)),  # the same beside (1, 2, 3): float positions from 0 lost it
    (4e8, (0.0, 0.0, 0.0)),  # 8e8 across: render() refused the default camera (eye 1.3e9 away)
])
def test_a_scaled_cloud_renders_as_the_unscaled_one(renderer, sphere, scale, offset):
    expected = render_default(renderer, sphere)
    assert drawn_fraction(expected) > 0.3
    actual = render_default(renderer, sphere * scale + np.array(offset))
    diff = np.abs(expected.astype(int) - actual.astype(int))
    # The same frame up to float rounding at the other scale (measured: a
    # handful of pixels 1 level apart).
    assert diff.mean() < 0.5, diff.mean()
    assert (diff.max(axis=2) <= 8).mean() > 0.99


def test_a_huge_clouds_turntable_and_front_door_render(renderer, sphere):
    huge = pbpr.PointCloud(sphere * 4e8)
    renderer.set_point_cloud(huge)
    frames = list(pbpr.turntable(renderer, 2, W, H, effect="normal"))
    assert all(drawn_fraction(f) > 0.2 for f in frames)
    painted = pbpr.render(huge, width=W, height=H)
    centre = painted[H // 2 - 8:H // 2 + 8, W // 2 - 8:W // 2 + 8].astype(float)
    assert abs(centre.mean() - painted[:6, :6].astype(float).mean()) > 20


def grid(n=60):
    u, v = np.meshgrid(np.linspace(-1, 1, n), np.linspace(-1, 1, n))
    return u.ravel(), v.ravel()


def test_a_flat_cloud_faces_the_default_camera(renderer):
    u, v = grid()
    image = render_default(renderer, np.stack([u, v, np.full_like(u, 0.5)], 1))
    assert drawn_fraction(image) > 0.3  # the square, seen face on
    # Its turntable: edge-on at a quarter turn, a line of it still drawn.
    frames = list(pbpr.turntable(renderer, 4, W, H, effect="normal", elevation=0.0))
    assert all(drawn_fraction(f) > 0.0 for f in frames)


def test_a_line_of_points_renders_a_line(renderer):
    t = np.linspace(0.0, 1.0, 300)
    image = render_default(renderer, np.stack([t, 2 * t, 3 * t], 1))
    assert 0.005 < drawn_fraction(image) < 0.3
    frames = list(pbpr.turntable(renderer, 2, W, H, effect="normal"))
    assert all(drawn_fraction(f) > 0.002 for f in frames)


@pytest.mark.parametrize("points", [[[1.0, 2.0, 3.0]], [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]]])
def test_fewer_points_than_a_surface_are_refused_and_drawn_as_points(renderer, points):
    cloud = pbpr.PointCloud(np.array(points))
    renderer.set_point_cloud(cloud)
    camera = renderer.default_camera(W / H)
    assert np.isfinite(camera.eye).all()
    for effect in ("normal", "painterly"):
        with pytest.raises(RuntimeError, match="at least 3 points"):
            renderer.render(camera, W, H, effect=effect)
    with pytest.raises(RuntimeError, match="at least 3 points"):
        next(pbpr.turntable(renderer, 2, W, H))
    dots = renderer.render(camera, W, H, effect="points")
    assert drawn_fraction(dots) > 0.0


def test_equal_colour_values_are_refused_as_a_value_error(renderer, sphere):
    # 5,5 fell back to the percentiles silently; 0,0 is the percentiles.
    renderer.set_point_cloud(pbpr.PointCloud(sphere))
    camera = renderer.default_camera(1.0)
    keys = {"eibpr.color": "elevation"}
    with pytest.raises(ValueError, match="eibpr.color_values: the colour values must be MIN,MAX"):
        renderer.render(camera, W, H, effect="normal",
                        overrides=dict(keys, **{"eibpr.color_values": [5, 5]}))
    style = pbpr.Style("default")
    with pytest.raises(ValueError, match="MIN < MAX"):
        style["eibpr.color_values"] = [5, 5]
    image = renderer.render(camera, W, H, effect="normal",
                            overrides=dict(keys, **{"eibpr.color_values": [0, 0]}))
    assert drawn_fraction(image) > 0.3
