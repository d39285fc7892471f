"""Every argument is checked at the call: a wrong type is a TypeError, a bad
value a ValueError (an integer no C++ type holds an OverflowError), each
naming the parameter in the module's own words; no pybind11 cast message
("Unable to cast", "incompatible function arguments") reaches a caller."""

import math

import numpy as np
import pytest

import pbpr

PYBIND11_WORDS = ("Unable to cast", "incompatible function arguments", "C++ type")


def expect(error, pattern, call):
    with pytest.raises(error, match=pattern) as e:
        call()
    assert not any(w in str(e.value) for w in PYBIND11_WORDS), str(e.value)
    return e.value


def test_set_point_cloud_of_none_is_a_type_error_not_a_crash(renderer):
    expect(TypeError, r"cloud: expected a pbpr.PointCloud, got NoneType",
           lambda: renderer.set_point_cloud(None))
    expect(TypeError, r"cloud: expected a pbpr.PointCloud, got numpy.ndarray",
           lambda: renderer.set_point_cloud(np.zeros((4, 3))))
    assert renderer.render(renderer.default_camera(), 16, 16).shape == (16, 16, 3)  # still set


# (call on a renderer r and its camera c, the exception, what the message says)
RENDERER_CASES = [
    (lambda r, c: pbpr.Renderer(5), TypeError, r"backend: expected a str, got int"),
    (lambda r, c: r.render(None, 16, 16), TypeError, r"camera: expected a pbpr.Camera, got NoneType"),
    (lambda r, c: r.render(c, "16", 16), TypeError, r"width: expected an integer, got str"),
    (lambda r, c: r.render(c, 16, 16.0), TypeError, r"height: expected an integer, got float"),
    (lambda r, c: r.render(c, 2**40, 16), OverflowError, r"width: 1099511627776 does not fit"),
    (lambda r, c: r.render(c, 16, 16, seed=1.5), TypeError, r"seed: expected an integer, got float"),
    (lambda r, c: r.render(c, 16, 16, seed="abc"), TypeError, r"seed: expected an integer, got str"),
    (lambda r, c: r.render(c, 16, 16, seed=2**70), ValueError,
     r"seed must be in 0 .. 4294967295, got 1180591620717411303424"),
    (lambda r, c: r.render(c, 16, 16, seed=-1), ValueError, r"seed must be in 0 .. 4294967295"),
    (lambda r, c: r.render(c, 16, 16, effect=None), TypeError, r"effect: expected a str"),
    (lambda r, c: r.render(c, 16, 16, style=None), TypeError, r"style: expected a style name"),
    (lambda r, c: r.render(c, 16, 16, overrides=5), TypeError, r"overrides: expected a dict"),
    (lambda r, c: r.render(c, 16, 16, overrides={1: 2}), TypeError,
     r"overrides: a key: expected a str, got int"),
    (lambda r, c: r.render(c, 16, 16, painterly__layers=object()), TypeError,
     r"style key 'painterly.layers': expected a str, a number, a bool or a list, got object"),
    (lambda r, c: r.render(c, 16, 16, **{"\udcff": 1}), ValueError,
     r"a keyword: '\\udcff' is not valid text"),
    (lambda r, c: r.render_aov(c, None, 16, 16), TypeError, r"name: expected a str, got NoneType"),
    (lambda r, c: r.render_aov(None, "depth", 16, 16), TypeError, r"camera: expected a pbpr.Camera"),
    (lambda r, c: r.default_camera("wide"), TypeError, r"aspect: expected a number, got str"),
    (lambda r, c: r.default_camera(math.nan), ValueError, r"aspect: expected a finite number"),
    (lambda r, c: r.turntable_camera(0, aspect=0), ValueError,
     r"aspect: expected width / height in \(0, 10000\], got 0"),
    (lambda r, c: r.turntable_camera(math.nan), ValueError, r"angle: expected a finite number .*, got nan"),
    (lambda r, c: r.turntable_camera(None), TypeError, r"angle: expected a number, got NoneType"),
    (lambda r, c: r.turntable_camera(0, fov=0), ValueError, r"fov: expected degrees in \(0, 180\), got 0"),
    (lambda r, c: r.turntable_camera(0, fov=math.inf), ValueError, r"fov: expected a finite number"),
    (lambda r, c: r.turntable_camera(0, axis=1), TypeError, r"axis: expected a str, got int"),
    (lambda r, c: r.turntable_camera(0, elevation="up"), TypeError, r"elevation: expected a number"),
    (lambda r, c: r.turntable_camera(0, distance="far"), TypeError, r"distance: expected a number"),
    (lambda r, c: r.turntable_camera(0, distance=math.nan), ValueError, r"distance: expected a finite"),
]


@pytest.mark.parametrize("call, error, pattern", RENDERER_CASES)
def test_renderer_arguments_are_checked_at_the_call(renderer, call, error, pattern):
    expect(error, pattern, lambda: call(renderer, renderer.default_camera()))


def test_camera_arguments_are_checked_at_the_call():
    expect(TypeError, r"eye: expected three numbers \(x, y, z\), got NoneType",
           lambda: pbpr.Camera(None, (0, 0, 0)))
    expect(TypeError, r"target: expected three numbers \(x, y, z\), got str",
           lambda: pbpr.Camera((0, 0, 1), "origin"))
    expect(ValueError, r"up: expected finite numbers", lambda: pbpr.Camera((0, 0, 1), (0, 0, 0),
                                                                          (0, math.nan, 0)))
    expect(TypeError, r"fov: expected a number, got str",
           lambda: pbpr.Camera((0, 0, 1), (0, 0, 0), fov="wide"))
    expect(ValueError, r"fov: expected degrees in \(0, 180\)",
           lambda: pbpr.Camera((0, 0, 1), (0, 0, 0), fov=0))
    camera = pbpr.Camera((0, 0, 1), (0, 0, 0))
    for name, value, error in [("eye", None, TypeError), ("target", (1, 2), ValueError),
                               ("up", (math.inf, 0, 0), ValueError), ("fov", 180, ValueError),
                               ("fov", None, TypeError)]:
        with pytest.raises(error, match=name):
            setattr(camera, name, value)
    assert camera.eye == (0, 0, 1) and camera.fov == 40  # unchanged by the refused values


def test_module_functions_check_their_arguments(tmp_path):
    image = np.zeros((4, 4, 3), np.uint8)
    cases = [
        (lambda: pbpr.load(None), TypeError, r"path: expected a path \(str, bytes or os.PathLike\)"),
        (lambda: pbpr.load(5), TypeError, r"path: expected a path .*, got int"),
        (lambda: pbpr.load([None]), TypeError, r"path: expected a path .*, got NoneType"),
        (lambda: pbpr.load("builtin:sphere", denoise=5), TypeError, r"denoise: expected a str"),
        (lambda: pbpr.render(None), TypeError, r"input: expected a file's path"),
        (lambda: pbpr.render("builtin:sphere", width="64"), TypeError, r"width: expected an integer"),
        (lambda: pbpr.render("builtin:sphere", height=2**70), OverflowError, r"height: .* does not fit"),
        (lambda: pbpr.write_image(None, image), TypeError, r"path: expected a path"),
        (lambda: pbpr.write_image(str(tmp_path / "a.png"), [[1]]), TypeError,
         r"image: expected a numpy array, got list"),
        (lambda: pbpr.write_image(str(tmp_path / "a.png"), None), TypeError,
         r"image: expected a numpy array, got NoneType"),
        (lambda: pbpr.read_image(None), TypeError, r"path: expected a path"),
        (lambda: pbpr.PointCloud(None), TypeError, r"points: expected a numpy array, got NoneType"),
        (lambda: pbpr.PointCloud("not an array"), TypeError, r"points: expected a numpy array, got str"),
        (lambda: pbpr.PointCloud(np.zeros((4, 3)), colors="red"), TypeError, r"colors: expected a numpy"),
        (lambda: pbpr.Style(5), TypeError, r"style: expected a style name, .* got int"),
        (lambda: pbpr.Style.load(None), TypeError, r"style: expected a style name"),
        (lambda: pbpr.Style()[5], TypeError, r"key: expected a str, got int"),
        (lambda: pbpr.Style().__setitem__(5, 1), TypeError, r"key: expected a str, got int"),
        (lambda: 5 in pbpr.Style(), TypeError, r"key: expected a str, got int"),
    ]
    for call, error, pattern in cases:
        expect(error, pattern, call)


@pytest.mark.parametrize("kwargs, error, pattern", [
    (dict(height=0), ValueError, r"image size 32 x 0"),
    (dict(seed=-1), ValueError, r"seed must be in 0 .. 4294967295"),
    (dict(seed=1.5), TypeError, r"seed: expected an integer, got float"),
    (dict(painterly__bogus=1), ValueError, r"unknown key 'painterly.bogus'"),
    (dict(fov=0), ValueError, r"fov: expected degrees in \(0, 180\)"),
    (dict(style=5), TypeError, r"style: expected a style name"),
    (dict(width="32"), TypeError, r"width: expected an integer"),
    (dict(frames=2.0), TypeError, r"frames: expected an integer, got float"),
])
def test_turntable_raises_at_the_call_not_at_the_first_frame(renderer, kwargs, error, pattern):
    arguments = dict(frames=2, width=32, height=32)
    arguments.update(kwargs)
    expect(error, pattern, lambda: pbpr.turntable(renderer, **arguments))


def test_turntable_checks_its_renderer():
    expect(TypeError, r"renderer: expected a pbpr.Renderer, got NoneType",
           lambda: pbpr.turntable(None))
    empty = pbpr.Renderer()
    try:
        expect(RuntimeError, r"call set_point_cloud", lambda: pbpr.turntable(empty, 2))
    finally:
        empty.close()
