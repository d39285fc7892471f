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


def test_library_errors_are_pbpr_error_subclasses(tmp_path):
    assert issubclass(pbpr.Error, RuntimeError)
    assert issubclass(pbpr.ContextError, pbpr.Error) and issubclass(pbpr.GlError, pbpr.Error)
    path = tmp_path / "broken.ply"
    path.write_bytes(b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                     b"property float y\nproperty float z\nend_header\n0 0 0\n")
    with pytest.raises(pbpr.Error, match="broken.ply"):
        pbpr.load(str(path))
    if os.environ.get("DISPLAY") is None:  # a window without a display: no context
        with pytest.raises(pbpr.ContextError, match="no OpenGL 3.3 core context could be created"):
            pbpr.Renderer(backend="glfw")


def test_a_message_with_bytes_that_are_not_utf8_arrives_escaped(tmp_path):
    ply = tmp_path / "header.ply"
    ply.write_bytes(b"ply\nformat \xff 1.0\nelement vertex 1\nend_header\n")
    with pytest.raises(pbpr.Error) as e:
        pbpr.load(str(ply))
    assert "header.ply" in str(e.value) and "\\xff" in str(e.value), str(e.value)
    png = tmp_path / "style.png"
    png.write_bytes(b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR" + bytes(range(256)))
    with pytest.raises(pbpr.Error) as e:
        pbpr.Style.load(str(png))
    assert "style.png: not valid JSON" in str(e.value) and "\\x89" in str(e.value), str(e.value)


def test_a_path_that_is_not_utf8_is_named_whole(tmp_path):
    raw = os.fsencode(str(tmp_path)) + b"/no\xffsuch.ply"
    for path in (raw, os.fsdecode(raw)):  # bytes, and str with surrogate escapes
        with pytest.raises(FileNotFoundError) as e:
            pbpr.load(path)
        assert str(e.value).endswith("/no\\xffsuch.ply: no such file"), str(e.value)
        with pytest.raises(FileNotFoundError, match=r"no\\xffsuch.ply"):
            pbpr.render(path)
    real = tmp_path / os.fsdecode(b"sph\xe9re.ply")
    real.write_bytes(b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                     b"property float z\nend_header\n0 0 0\n1 1 1\n")
    cloud = pbpr.load(os.fsencode(str(real)))
    assert len(cloud) == 2  # the bytes reach the file system as given
    assert "sph\\xe9re.ply" in cloud.name and "sph\\xe9re.ply" in repr(cloud), repr(cloud)


def test_a_path_with_a_nul_byte_says_so(tmp_path):
    path = str(tmp_path / "a\0b.ply")
    image = np.zeros((2, 2, 3), np.uint8)
    for call in (lambda: pbpr.load(path), lambda: pbpr.render(path), lambda: pbpr.read_image(path),
                 lambda: pbpr.write_image(path.replace(".ply", ".png"), image),
                 lambda: pbpr.Style.load(path.replace(".ply", ".json"))):
        with pytest.raises(ValueError, match=r"contains a NUL byte") as e:
            call()
        assert "a\\x00b" in str(e.value)


@pytest.mark.parametrize("ext", [".png", ".jpg", ".bmp", ".webp"])
def test_float_images_are_refused_by_8_bit_formats_not_written_black(tmp_path, ext):
    path = tmp_path / ("frame" + ext)
    with pytest.raises(ValueError, match=r"cannot hold float32 values; \.tif/\.tiff does"):
        pbpr.write_image(str(path), np.full((4, 4, 3), 0.5, np.float32))
    assert not path.exists()
    if ext == ".png":  # a 16-bit format
        pbpr.write_image(str(path), np.full((4, 4, 3), 40000, np.uint16))
        assert (pbpr.read_image(str(path)) == 40000).all()
    else:
        with pytest.raises(ValueError, match=r"cannot hold uint16 values"):
            pbpr.write_image(str(path), np.full((4, 4, 3), 40000, np.uint16))


@pytest.mark.parametrize("channels", [1, 3, 4])
def test_float_tiff_round_trips_exactly(tmp_path, channels):
    rng = np.random.default_rng(7)
    shape = (5, 6) if channels == 1 else (5, 6, channels)
    image = rng.normal(size=shape).astype(np.float32)
    image.flat[0] = 0.1
    path = str(tmp_path / "aov.tiff")
    pbpr.write_image(path, image)
    back = pbpr.read_image(path)
    assert back.dtype == np.float32
    np.testing.assert_array_equal(back, image)  # lossless: no 8-bit step, no LogLuv


@pytest.mark.parametrize("shape", [(0, 0, 3), (0, 4), (4, 0, 3)])
def test_an_empty_image_is_a_value_error_naming_the_shape(tmp_path, shape):
    with pytest.raises(ValueError, match=r"image: expected at least one pixel .* got shape " +
                       str(shape).replace("(", r"\(").replace(")", r"\)")):
        pbpr.write_image(str(tmp_path / "empty.png"), np.zeros(shape, np.uint8))
