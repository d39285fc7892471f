"""Exceptions: the library's usage errors as ValueError, data errors as
RuntimeError, file problems as OSError, each with the library's message."""

import os

import numpy as np
import pytest

import pbpr


def test_a_missing_file_is_file_not_found_naming_it(tmp_path):
    path = str(tmp_path / "no-such-cloud.ply")
    with pytest.raises(FileNotFoundError) as e:
        pbpr.load(path)
    assert str(e.value) == path + ": no such file"  # the library's message
    assert isinstance(e.value, OSError)


def test_a_folder_is_is_a_directory_error(tmp_path):
    with pytest.raises(IsADirectoryError, match="is a folder, not a point file"):
        pbpr.load(str(tmp_path))


@pytest.mark.skipif(os.geteuid() == 0, reason="root reads any file")
def test_an_unreadable_file_is_permission_error(tmp_path, sphere_ply):
    path = tmp_path / "locked.ply"
    path.write_bytes(open(sphere_ply, "rb").read())
    path.chmod(0)
    with pytest.raises(PermissionError, match="locked.ply"):
        pbpr.load(str(path))


def test_a_corrupt_file_is_runtime_error_naming_it(tmp_path):
    path = tmp_path / "broken.ply"
    path.write_bytes(b"ply\nformat binary_little_endian 1.0\nelement vertex 100\n"
                     b"property float x\nproperty float y\nproperty float z\nend_header\n" + b"\0" * 12)
    with pytest.raises(RuntimeError) as e:
        pbpr.load(str(path))
    assert str(path) in str(e.value)
    assert not isinstance(e.value, OSError)


def test_usage_errors_are_value_errors():
    with pytest.raises(ValueError, match="builtin:nothing"):
        pbpr.load("builtin:nothing")
    with pytest.raises(ValueError, match="unknown denoising step 'bogus'"):
        pbpr.load("builtin:sphere", denoise="bogus")
    with pytest.raises(ValueError, match="unknown style 'no-such-style'"):
        pbpr.Style.load("no-such-style")
    with pytest.raises(ValueError, match="vulkan"):
        pbpr.Renderer(backend="vulkan")
    with pytest.raises(ValueError, match="eye"):
        pbpr.Camera((0, 0, 1), (0, 0, 1))  # eye at the target
    with pytest.raises(ValueError, match="target: expected three numbers"):
        pbpr.Camera((0, 0, 1), (0, 0))


def test_render_errors(renderer):
    camera = renderer.default_camera(1.0)
    with pytest.raises(ValueError, match="image size 0 x 64"):
        renderer.render(camera, 0, 64)
    with pytest.raises(ValueError, match="unknown effect 'oil'"):
        renderer.render(camera, 64, 64, effect="oil")
    with pytest.raises(ValueError, match="unknown key 'painterly.nonsense'"):
        renderer.render(camera, 64, 64, painterly__nonsense=1)
    with pytest.raises(ValueError, match="AOV|aov"):
        renderer.render_aov(camera, "albedo", 64, 64)
    empty = pbpr.Renderer()
    with pytest.raises(RuntimeError, match="call set_point_cloud"):
        empty.render(camera, 64, 64)
    empty.close()
    with pytest.raises(RuntimeError, match="closed"):
        empty.default_camera(1.0)


def test_read_image_of_a_missing_file(tmp_path):
    with pytest.raises(FileNotFoundError, match="missing.png"):
        pbpr.read_image(str(tmp_path / "missing.png"))
    with pytest.raises(ValueError, match="image: expected uint8, uint16 or float32"):
        pbpr.write_image(str(tmp_path / "x.png"), np.zeros((4, 4, 3), np.int64))
