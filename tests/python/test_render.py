"""Renderer.render and render_aov: shapes, content, and the same pixels as
pbpr-batch render of the same file and camera."""

import subprocess

import numpy as np
import pytest

import pbpr


W, H = 160, 120


def test_render_returns_an_rgb_image(renderer):
    image = renderer.render(renderer.default_camera(W / H), W, H)
    assert image.shape == (H, W, 3) and image.dtype == np.uint8
    # The sphere fills the middle, painted; the corners are the canvas.
    centre = image[H // 2 - 10:H // 2 + 10, W // 2 - 10:W // 2 + 10].astype(float)
    corner = image[:10, :10].astype(float)
    assert abs(centre.mean() - corner.mean()) > 20 and centre.std() > 2
    assert renderer.last_stats["total_ms"] > 0
    # The coarse strokes: the style's 14 pixels or wider (a sparse cloud).
    assert renderer.last_stats["stroke_size_px"] >= 14
    assert renderer.last_stats["tiles"] == 1


def test_render_matches_pbpr_batch(renderer, sphere_ply, batch, tmp_path):
    # Same file, same default camera and style: pbpr-batch's PNG and the
    # array agree. The frame is deterministic on one backend; the
    # tolerance (mean 0.5 of 255, 99.5 % of pixels within 8) leaves room for
    # the CLI's context being a different backend from the module's.
    out = tmp_path / "batch.png"
    subprocess.run([batch, "render", sphere_ply, "-o", str(out), "--width", str(W),
                    "--height", str(H), "--backend", renderer.backend], check=True,
                   capture_output=True)
    expected = pbpr.read_image(str(out))
    actual = renderer.render(renderer.default_camera(W / H), W, H)
    assert expected.shape == actual.shape
    diff = np.abs(expected.astype(int) - actual.astype(int))
    assert diff.mean() < 0.5, diff.mean()
    assert (diff.max(axis=2) <= 8).mean() > 0.995


def test_effects_styles_and_seed(renderer):
    camera = renderer.default_camera(W / H)
    painterly = renderer.render(camera, W, H)
    normal = renderer.render(camera, W, H, effect="normal")
    points = renderer.render(camera, W, H, effect="points")
    sketch = renderer.render(camera, W, H, style="sketch")
    other_seed = renderer.render(camera, W, H, seed=7)
    for image in (normal, points, sketch, other_seed):
        assert image.shape == (H, W, 3)
        assert np.abs(image.astype(int) - painterly).mean() > 0.5
    # A frame depends only on its inputs.
    np.testing.assert_array_equal(renderer.render(camera, W, H), painterly)


def test_overrides_by_dict_and_by_keywords(renderer):
    camera = renderer.default_camera(W / H)
    one_layer = renderer.render(camera, W, H, overrides={"painterly.layers": 1})
    by_keyword = renderer.render(camera, W, H, painterly__layers=1)
    np.testing.assert_array_equal(one_layer, by_keyword)
    assert np.abs(one_layer.astype(int) - renderer.render(camera, W, H)).mean() > 0.5
    # Booleans, strings and lists go through --set's parsing.
    image = renderer.render(camera, W, H, painterly__post__canvas_grain=False,
                            painterly__brush="round")
    assert image.shape == (H, W, 3)
    image = renderer.render(camera, W, H, effect="normal", eibpr__background=[0, 0, 0])
    assert (image[0, 0] == 0).all()
    style = pbpr.Style.load("default")
    style["eibpr.background"] = [0.0, 0.0, 1.0]
    blue = renderer.render(camera, W, H, effect="normal", style=style)
    assert tuple(blue[0, 0]) == (0, 0, 255)  # RGB order
    with pytest.raises(ValueError, match="given twice"):
        renderer.render(camera, W, H, overrides={"painterly.layers": 1}, painterly__layers=2)
    with pytest.raises(ValueError, match="painterly.layers"):
        renderer.render(camera, W, H, painterly__layers=9)


def test_render_aov_normal_and_depth(renderer):
    camera = renderer.default_camera(W / H)
    normal = renderer.render_aov(camera, "normal", W, H)
    depth = renderer.render_aov(camera, "depth", W, H)
    assert normal.shape == (H, W, 3) and normal.dtype == np.float32
    assert depth.shape == (H, W) and depth.dtype == np.float32
    drawn = depth > 0
    assert 0.2 < drawn.mean() < 0.9
    length = np.linalg.norm(normal, axis=2)
    np.testing.assert_allclose(length[drawn], 1.0, atol=1e-3)  # unit where drawn
    assert (normal[~drawn] == 0).all()  # 0 where nothing is drawn
    # Eye space, +z toward the camera: the sphere's front faces the eye
    # (over a sphere's disc the median n.z is about sqrt(1/2)).
    assert (normal[drawn][:, 2] > 0).mean() > 0.97
    assert np.median(normal[drawn][:, 2]) > 0.65
    # On the right half the normals point right (+x), on the top half up
    # (+y; row 0 is the top): eye-space axes, not the image's.
    right, top = drawn.copy(), drawn.copy()
    right[:, :W // 2] = False
    top[H // 2:, :] = False
    # (over a half disc the mean is 4 / (3 pi) = 0.42; the bumps and the
    # perspective make it less)
    assert normal[right][:, 0].mean() > 0.2 and normal[drawn & ~right][:, 0].mean() < -0.2
    assert normal[top][:, 1].mean() > 0.2 and normal[drawn & ~top][:, 1].mean() < -0.2
    # Depth: eye distance to the sphere's front, about the camera distance - 1.
    eye = np.array(camera.eye)
    distance = np.linalg.norm(eye - np.array(camera.target))
    assert abs(depth[H // 2, W // 2] - (distance - 1.0)) < 0.15
    color = renderer.render_aov(camera, "color", W, H)
    assert color.shape == (H, W, 3) and color.dtype == np.uint8


def test_a_cloud_from_arrays_renders_like_its_file(sphere_arrays, sphere_ply):
    points, colors = sphere_arrays
    r = pbpr.Renderer()
    r.set_point_cloud(pbpr.PointCloud(points.astype(np.float32), colors))
    from_arrays = r.render(r.default_camera(W / H), W, H)
    r.set_point_cloud(pbpr.load(sphere_ply))
    from_file = r.render(r.default_camera(W / H), W, H)
    assert np.abs(from_arrays.astype(int) - from_file).mean() < 0.5
    r.close()


def test_turntable_yields_its_frames(renderer):
    frames = list(pbpr.turntable(renderer, 4, 64, 48, effect="normal"))
    assert len(frames) == 4
    assert all(f.shape == (48, 64, 3) for f in frames)
    # The sphere's colours are by direction: each quarter turn shows others.
    assert np.abs(frames[0].astype(int) - frames[1]).mean() > 1.0
    # The first frame is the turntable camera at 0 degrees.
    first = renderer.render(renderer.turntable_camera(0.0, 64 / 48), 64, 48, effect="normal")
    np.testing.assert_array_equal(frames[0], first)
    with pytest.raises(ValueError, match="axis must be x, y or z"):
        pbpr.turntable(renderer, 4, axis="w")  # at the call, not at the first frame
    with pytest.raises(ValueError, match="frames must be"):
        pbpr.turntable(renderer, 0)


def test_write_and_read_image_round_trip(tmp_path, renderer):
    image = renderer.render(renderer.default_camera(W / H), W, H)
    path = tmp_path / "frame.png"
    pbpr.write_image(path, image)
    np.testing.assert_array_equal(pbpr.read_image(path), image)
