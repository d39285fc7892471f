"""pbpr.render, the front door: a file or a cloud to a numpy image in one
call, as pbpr-batch render paints it; its errors; README.md's Python example."""

import os
import pathlib
import re
import subprocess

import numpy as np
import pytest

import pbpr

W, H = 160, 120
README = pathlib.Path(__file__).resolve().parents[2] / "README.md"


def painted_fraction(image):
    """The share of pixels that differ from the canvas (the top-left corner)."""
    return (np.abs(image.astype(int) - image[0, 0].astype(int)).max(axis=2) > 40).mean()


def test_render_paints_a_file_in_one_call(sphere_ply):
    image = pbpr.render(sphere_ply, style="impasto", width=W, height=H)
    assert image.shape == (H, W, 3) and image.dtype == np.uint8
    assert 0.1 < painted_fraction(image) < 0.9


def test_render_matches_pbpr_batch(sphere_ply, batch, tmp_path):
    # The same file, style and size: pbpr-batch's PNG and the array agree (the
    # tolerance of test_render.py's comparison: both take their backend from
    # PBPR_BACKEND, else auto, but a machine may give them different ones).
    out = tmp_path / "batch.png"
    subprocess.run([batch, "render", sphere_ply, "-o", str(out), "--style", "impasto",
                    "--width", str(W), "--height", str(H)], check=True, capture_output=True)
    expected = pbpr.read_image(str(out))
    actual = pbpr.render(sphere_ply, style="impasto", width=W, height=H)
    assert expected.shape == actual.shape
    diff = np.abs(expected.astype(int) - actual.astype(int))
    assert diff.mean() < 0.5, diff.mean()
    assert (diff.max(axis=2) <= 8).mean() > 0.995


def test_render_takes_a_cloud_a_style_and_overrides(sphere_ply, renderer):
    cloud = pbpr.load(sphere_ply)
    by_path = pbpr.render(sphere_ply, "sketch", W, H)
    by_cloud = pbpr.render(cloud, pbpr.Style("sketch"), W, H)
    np.testing.assert_array_equal(by_path, by_cloud)
    # The full API's frame of the same cloud: the default camera, the style's seed.
    full = renderer.render(renderer.default_camera(W / H), W, H, style="sketch", seed=None)
    np.testing.assert_array_equal(by_cloud, full)
    one_layer = pbpr.render(cloud, "sketch", W, H, painterly__layers=1)
    assert np.abs(one_layer.astype(int) - by_cloud).mean() > 0.5
    assert len(cloud) > 0  # the Python cloud is left as it was


def test_render_errors(tmp_path):
    with pytest.raises(FileNotFoundError, match="no-such-scan.ply"):
        pbpr.render(tmp_path / "no-such-scan.ply")
    with pytest.raises(ValueError, match="no-such-style"):
        pbpr.render("builtin:sphere", style="no-such-style")
    with pytest.raises(ValueError):
        pbpr.render("builtin:sphere", width=0)
    with pytest.raises(ValueError):
        pbpr.render("builtin:sphere", width=100000)
    with pytest.raises(ValueError, match="nonsense"):
        pbpr.render("builtin:sphere", nonsense__key=1)


def test_the_shared_renderer_is_released_and_made_again():
    first = pbpr.render("builtin:sphere", width=64, height=48)
    pbpr.release_shared_renderer()
    np.testing.assert_array_equal(pbpr.render("builtin:sphere", width=64, height=48), first)


def test_the_readme_example_runs(tmp_path):
    # README.md's first ```python cell, as written: run from a checkout's
    # place, with the shared data beside it (../shared/data).
    data = os.environ.get("PBPR_DATA_DIR", "")
    if not os.path.exists(os.path.join(data, "bunny_scans", "bun.conf")):
        pytest.skip(f"no bunny_scans/bun.conf in PBPR_DATA_DIR ('{data}'; ctest sets it)")
    cell = re.findall(r"```python\n(.*?)```", README.read_text(), re.S)[0]
    assert "pbpr.render(" in cell
    (tmp_path / "shared").mkdir()
    (tmp_path / "shared" / "data").symlink_to(os.path.abspath(data))
    checkout = tmp_path / "libpbpr"
    checkout.mkdir()
    here = os.getcwd()
    os.chdir(checkout)
    try:
        exec(compile(cell, str(README), "exec"), {})
    finally:
        os.chdir(here)
    image = pbpr.read_image(checkout / "bunny.png")
    assert image.shape == (600, 800, 3)
    assert 0.05 < painted_fraction(image) < 0.8
