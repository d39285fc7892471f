"""Fuzzing of the Python API's arguments (hypothesis): PointCloud, Camera,
Renderer and its cameras, render and render_aov, pbpr.render, turntable,
Style, load, read_image and write_image, each with arguments drawn from valid
and invalid ones (wrong types, None, NaN and infinities, sizes huge, negative
or zero, empty, one-point, collinear and NaN-holding arrays of many dtypes and
shapes, style keys and values, paths that are missing, folders, hold a NUL or
are not UTF-8, image files of every extension).

The contract every call must keep: it returns (a render: an image of the
size asked for), or it raises TypeError, ValueError, OverflowError, OSError or
a pbpr.Error (KeyError for a style key that does not exist, as a mapping
does), with a message of the library's own: not empty, not pybind11's cast
message or list of overloads, not a raw C++ or OpenCV one. A crash kills
pytest, which fails the ctest case (python_fuzz).

Bounded and repeatable: derandomized (the same examples every run), no
example database, each test's max_examples times PBPR_FUZZ_SCALE (1 when
unset; the ASan tree runs a quarter, docs/testing.md). Images are at most 32 x 32.
"""

import math
import os
import pathlib
import re

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from hypothesis.control import currently_in_test_context
from hypothesis.extra import numpy as hnp

import pbpr

FUZZ_SCALE = float(os.environ.get("PBPR_FUZZ_SCALE", "1"))

# The exceptions a call may raise: Python's own for a wrong type or value or a
# file, and the package's data errors (pbpr.Error and its subclasses).
ALLOWED_ERRORS = (TypeError, ValueError, OverflowError, OSError) + (
    (pbpr.Error,) if hasattr(pbpr, "Error") else ())

# What a render with a camera the renderer made may raise: a refusal of the
# cloud (too few points for a surface, say), never a complaint about its
# own camera.
DATA_ERRORS = (pbpr.Error,) if hasattr(pbpr, "Error") else ()

# Messages that are not the library's: pybind11's casts, overload lists and
# return values, OpenCV's assertions, the C++ standard library's exceptions.
FOREIGN_MESSAGE = re.compile(
    r"Unable to cast|incompatible (function|constructor) arguments|"
    r"Unable to convert function return value|return_value_policy|"
    r"OpenCV\(|error: \(-\d+|Assertion failed|std::|basic_string|bad_alloc|"
    r"bad_array_new_length|vector::|_M_\w|\bsto(i|l|ul|ll|f|d)\b|what\(\)")


def fuzz_settings(examples):
    return settings(max_examples=max(1, int(examples * FUZZ_SCALE)), derandomize=True,
                    database=None, deadline=None, print_blob=False,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                           HealthCheck.filter_too_much])


def outcome(text):
    """A hypothesis event, when a hypothesis test is running."""
    if currently_in_test_context():
        event(text)


def attempt(call, *args, allowed=ALLOWED_ERRORS, **kwargs):
    """call(*args, **kwargs) under the contract: (True, result), or (False,
    the error) for an allowed error with a message of its own. Anything else
    fails the test, naming the call and its arguments. The outcome is a
    hypothesis event (--hypothesis-show-statistics counts them)."""
    name = getattr(call, "__name__", "call")
    shown = f"{getattr(call, '__qualname__', call)}(*{args!r}, **{kwargs!r})"
    try:
        result = call(*args, **kwargs)
        outcome(f"{name}: returned")
        return True, result
    except allowed as e:
        outcome(f"{name}: {type(e).__name__}")
        message = str(e).strip()
        assert message, f"{shown} raised {type(e).__name__} with an empty message"
        assert not FOREIGN_MESSAGE.search(message), \
            f"{shown} raised {type(e).__name__} with a message not of the library's: {message!r}"
        return False, e
    except Exception as e:  # noqa: BLE001: every other type breaks the contract
        raise AssertionError(f"{shown} raised {type(e).__name__}: {e}") from e


def check_image(image, width, height, channels=(3, 4), dtype=np.uint8):
    assert isinstance(image, np.ndarray), f"not an array: {type(image).__name__}"
    assert image.dtype == dtype, f"dtype {image.dtype}, expected {np.dtype(dtype)}"
    assert image.shape[:2] == (height, width), f"shape {image.shape} for {width} x {height}"
    if channels is None:
        assert image.ndim == 2, f"shape {image.shape}, expected H x W"
    else:
        assert image.ndim == 3 and image.shape[2] in channels, f"shape {image.shape}"


# --- Values ------------------------------------------------------------------

def mostly(valid, *invalid, weight=6):
    """`valid` weight times in weight + 1, else one of `invalid`: with several
    arguments per call, most calls then spoil one or two and keep the rest
    valid, so that the checks behind the first one are reached too."""
    spoiled = st.one_of(*invalid)
    return st.integers(0, weight).flatmap(lambda i: spoiled if i == weight else valid)


NAN, INF = float("nan"), float("inf")
EXTREME_FLOATS = st.sampled_from([NAN, INF, -INF, 0.0, -0.0, 1e-300, -1e-45, 1e-8, 3.5e38,
                                  1e39, 1e300, -1e300, 5e8])
EXTREME_INTS = st.sampled_from([-2**70, -2**63, -2**31 - 1, -2**31, -1, 0, 2**31 - 1, 2**31,
                                2**32, 2**63, 2**64, 2**70])
ANY_FLOAT = st.floats(-100, 100) | EXTREME_FLOATS | st.floats()
SMALL_ARRAYS = hnp.arrays(st.sampled_from([np.float64, np.float32, np.int64, np.uint8, np.bool_]),
                          hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=3))
# Values of the wrong type for almost every parameter.
JUNK = st.one_of(
    st.none(), st.booleans(), st.integers(-10, 10), EXTREME_INTS, ANY_FLOAT,
    st.text(max_size=6), st.binary(max_size=6), st.lists(st.integers(-3, 3), max_size=4),
    st.tuples(), st.dictionaries(st.text(max_size=3), st.integers(), max_size=2),
    st.just(object()), st.just(complex(1, 2)), SMALL_ARRAYS)

SIZES_VALID = st.integers(1, 32)
SIZES = mostly(SIZES_VALID, st.integers(-3, 0), EXTREME_INTS,
               st.sampled_from([65537, 10**6, 10**9, 16.0, 16.5, NAN, INF, "16", None, True]),
               st.just(np.int64(8)), st.just(np.float32(8)))

VEC3_FINITE = st.tuples(st.floats(-5, 5), st.floats(-5, 5), st.floats(-5, 5))
VEC3 = mostly(
    VEC3_FINITE | st.lists(st.floats(-5, 5), min_size=3, max_size=3) |
    hnp.arrays(st.sampled_from([np.float64, np.float32, np.int32]), (3,), elements=st.integers(-5, 5)),
    st.tuples(ANY_FLOAT, ANY_FLOAT, ANY_FLOAT), st.lists(st.floats(-5, 5), max_size=5),
    hnp.arrays(st.sampled_from([np.float64, np.float32, np.int32, np.uint8, np.complex64]),
               st.sampled_from([(3,), (2,), (4,), (1, 3), (3, 1), ()])),
    JUNK)

FOV = mostly(st.floats(1, 170), ANY_FLOAT, st.sampled_from([0.0, 180.0, 179.99, 0.01, -40.0]),
             JUNK)


# --- Arrays ------------------------------------------------------------------

POINT_DTYPES = [np.float64, np.float32, np.float16, np.int64, np.int32, np.uint8, np.int8,
                np.uint16, np.bool_, np.complex128, np.object_]


def degenerate_points(kind, n, rng):
    """An N x 3 float64 cloud of a shape that framing and PCA find hard."""
    if kind == "collinear":
        return np.outer(rng.uniform(-1, 1, n), [1.0, 2.0, -0.5]) + [3.0, 0.0, 1.0]
    if kind == "flat":
        return np.column_stack([rng.uniform(-1, 1, n), rng.uniform(-1, 1, n), np.zeros(n)])
    if kind == "same":
        return np.tile([[1.0, 2.0, 3.0]], (n, 1))
    if kind == "tiny":
        return rng.normal(scale=1e-8, size=(n, 3))
    if kind == "huge":
        return rng.normal(scale=5e8, size=(n, 3))
    if kind == "far":
        return rng.normal(size=(n, 3)) + 2e9
    if kind == "float32 overflow":
        return rng.normal(size=(n, 3)) * 1e39
    return rng.normal(size=(n, 3))


@st.composite
def point_arrays(draw):
    """Points of every dtype and shape, valid clouds among them."""
    n = draw(st.sampled_from([5, 1, 2, 3, 17, 64, 300, 0]))
    kind = draw(st.sampled_from(["sphere"] * 6 + ["collinear", "flat", "same", "tiny", "huge",
                                 "far", "float32 overflow", "drawn", "shape", "junk"]))
    if kind == "junk":
        return draw(JUNK)
    if kind == "drawn":
        dtype = draw(st.sampled_from(POINT_DTYPES[:-1]))
        return draw(hnp.arrays(dtype, (n, 3)))
    points = degenerate_points(kind, n, np.random.default_rng(n))
    if kind == "shape":
        points = draw(st.sampled_from([
            points[:, :2], np.hstack([points, points[:, :1]]), points.T, points.reshape(-1),
            points[:, :, None], np.asarray(points[0, 0]) if n else np.zeros(()), points.T.T,
            np.asfortranarray(points), points[::2], np.zeros((n, 3, 3))]))
    if draw(st.integers(0, 3)) == 0 and points.size:
        points = np.array(points)
        flat = points.reshape(-1)
        flat[draw(st.integers(0, flat.size - 1))] = draw(st.sampled_from([NAN, INF, -INF, 1e300]))
    dtype = draw(st.sampled_from(POINT_DTYPES[:3] * 6 + POINT_DTYPES))
    with np.errstate(all="ignore"):
        points = points.astype(dtype)
    if draw(st.booleans()):
        points.flags.writeable = False
    return points


@st.composite
def per_point_arrays(draw, rows, columns):
    """Colours (columns 3) or intensities (columns None) for `rows` points, or not."""
    kind = draw(st.sampled_from(["none"] * 3 + ["good"] * 3 + ["rows", "dtype", "nan", "junk"]))
    if kind == "none":
        return None
    if kind == "junk":
        return draw(JUNK)
    shape = (rows,) if columns is None else (rows, columns)
    if kind == "rows":
        shape = draw(st.sampled_from([(rows + 1,) + shape[1:], (max(rows - 1, 0),) + shape[1:],
                                      (rows, 4), (rows, 1), (rows, 2, 2), ()]))
    dtype = np.uint8 if columns and kind == "good" else np.float32
    if kind == "dtype":
        dtype = draw(st.sampled_from(POINT_DTYPES[:-1]))
    values = draw(hnp.arrays(dtype, shape, elements=None if kind in ("dtype", "nan") else
                             hnp.from_dtype(np.dtype(dtype), allow_nan=False, allow_infinity=False,
                                            min_value=0, max_value=1 if dtype != np.uint8 else 255)))
    if kind == "nan" and values.size and values.dtype.kind == "f":
        values.reshape(-1)[0] = NAN
    return values


def rows_of(points):
    shape = getattr(points, "shape", ())
    return shape[0] if shape else 0


# --- Style keys, values and paths ------------------------------------------

STYLE_KEYS = pbpr.Style().keys()
STYLE_VALUE = st.one_of(
    st.sampled_from([0, 1, 2, -1, 0.5, 1.5, 3, "flat", "pca", "auto", "turbo", "pixels", True,
                     False, [0.5, 0.5, 0.5], [1.0, 0.0], [], [NAN, 0, 0], "", "none"]),
    EXTREME_FLOATS, EXTREME_INTS, JUNK)
STYLE_KEY = st.one_of(st.sampled_from(STYLE_KEYS), st.sampled_from(STYLE_KEYS),
                      st.text(max_size=12), st.sampled_from(["", ".", "painterly", "eibpr.",
                                                             "painterly.post", "name",
                                                             "painterly..layers"]), JUNK)
STYLE_KEY_TEXT = mostly(st.sampled_from(STYLE_KEYS), st.text(max_size=12),
                        st.sampled_from(["", ".", "painterly", "painterly..layers"]), weight=3)
OVERRIDES = mostly(st.none(), st.dictionaries(STYLE_KEY_TEXT | st.integers(), STYLE_VALUE,
                                              max_size=3), JUNK, weight=3)


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """Files and folders the paths point at: a PNG, a JSON preset, a JSON
    that is not a preset, a PLY (and one with a 0xff byte in its header), a
    folder, text with a NUL."""
    d = tmp_path_factory.mktemp("fuzz-files")
    png = d / "image.png"
    pbpr.write_image(png, np.full((4, 4, 3), 200, np.uint8))
    (d / "preset.json").write_text(pbpr.Style("impasto").to_json())
    (d / "list.json").write_text("[1, 2, 3]")
    (d / "broken.json").write_bytes(b'{"painterly": {"layers": \xff}}')
    (d / "cloud.ply").write_bytes(b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                  b"property float y\nproperty float z\nend_header\n"
                                  b"0 0 0\n1 0 0\n0 1 0\n")
    (d / "bad-header.ply").write_bytes(b"ply\nformat ascii 1.0\nelement vertex 1\xff\n"
                                       b"property float x\nend_header\n0\n")
    (d / "cloud.xyz").write_bytes(b"0 0 0\n1 1 1\n\x00\x00\n")
    (d / "folder.ply").mkdir()
    return d


def path_strategy(files, names):
    """Paths to `names` in the files folder and paths that cannot be opened,
    as str, bytes and pathlib.Path."""
    existing = [files / n for n in names]
    return st.one_of(
        st.sampled_from(existing), st.sampled_from([str(p) for p in existing]),
        st.sampled_from([files, files / "folder.ply", files / "missing.ply", files / "no" / "x.ply",
                         str(files) + "/a\0b.ply", "", "\0", os.fsdecode(b"/tmp/\xff\xfe.ply"),
                         bytes(files / "cloud.ply"), bytes(files) + b"/\xff.ply",
                         pathlib.Path("relative-missing.json")]),
        st.text(max_size=8), JUNK)


# --- Tests: clouds -----------------------------------------------------------

@pytest.fixture(scope="module")
def fuzz_renderer():
    """A renderer whose cloud the tests replace (the session's `renderer` keeps its sphere)."""
    r = pbpr.Renderer()
    yield r
    r.close()


@fuzz_settings(1000)
@given(data=st.data(), points=point_arrays(),
       effect=st.sampled_from(["painterly", "normal", "points"]),
       draw_it=mostly(st.just(True), st.just(False), weight=3))
def test_point_cloud_arguments(fuzz_renderer, data, points, effect, draw_it):
    rows = rows_of(points)
    colors = data.draw(per_point_arrays(rows, 3), "colors")
    intensity = data.draw(per_point_arrays(rows, None), "intensity")
    ok, cloud = attempt(pbpr.PointCloud, points, colors, intensity)
    if not ok:
        return
    assert len(cloud) == rows
    repr(cloud)
    assert cloud.points.shape == (rows, 3)
    if not draw_it:
        return
    ok, _ = attempt(fuzz_renderer.set_point_cloud, cloud)
    if not ok:
        return
    extent = np.ptp(cloud.points, axis=0) if rows else np.zeros(3)
    outcome(f"rendered: {np.count_nonzero(extent > 1e-6 * max(extent.max(), 1e-300))}-dimensional")
    # A cloud the renderer took has a camera that frames it, and that camera
    # renders (or the effect refuses the cloud, naming why).
    ok, camera = attempt(fuzz_renderer.default_camera, 1.0)
    assert ok, f"default_camera() of a cloud set_point_cloud took: {camera}"
    ok, image = attempt(fuzz_renderer.render, camera, 16, 12, effect=effect)
    assert ok or isinstance(image, DATA_ERRORS), \
        f"render() with the default camera of a cloud the renderer took: {image!r}"
    if ok:
        check_image(image, 16, 12)


def test_every_degenerate_shape_loads_and_renders_or_is_refused(fuzz_renderer):
    """The shapes point_arrays() draws from, each at each size and float
    dtype, without leaving it to the draw: PointCloud refuses the cloud, or
    the renderer takes it and frames it, and the points effect renders it
    (the surface effects may refuse too few points, with pbpr.Error)."""
    failures = []
    for kind in ["sphere", "collinear", "flat", "same", "tiny", "huge", "far", "float32 overflow"]:
        for n in (1, 2, 3, 5, 64):
            for dtype in (np.float64, np.float32):
                with np.errstate(over="ignore"):
                    points = degenerate_points(kind, n, np.random.default_rng(n)).astype(dtype)
                ok, cloud = attempt(pbpr.PointCloud, points)
                if not ok:
                    continue
                for effect in ("points", "normal"):
                    try:
                        fuzz_renderer.set_point_cloud(cloud)
                        camera = fuzz_renderer.default_camera(1.0)
                        image = fuzz_renderer.render(camera, 16, 12, effect=effect)
                        check_image(image, 16, 12)
                    except DATA_ERRORS if effect != "points" else ():
                        pass
                    except Exception as e:  # noqa: BLE001: every failure is listed
                        failures.append(f"{kind}, {n} points, {np.dtype(dtype)}, {effect}: "
                                        f"{type(e).__name__}: {e}")
    assert not failures, "clouds PointCloud took that do not render:\n" + "\n".join(failures)


@fuzz_settings(240)
@given(cloud=JUNK | st.sampled_from(["builtin:scene", "cloud.ply"]))
def test_set_point_cloud_arguments(fuzz_renderer, cloud):
    attempt(fuzz_renderer.set_point_cloud, cloud)


# --- Tests: cameras ----------------------------------------------------------

@fuzz_settings(800)
@given(eye=VEC3, target=VEC3, up=VEC3, fov=FOV, attribute=st.sampled_from(["eye", "target", "up",
                                                                           "fov", None]),
       value=VEC3 | FOV, width=SIZES, height=SIZES)
def test_camera_arguments(renderer, eye, target, up, fov, attribute, value, width, height):
    ok, camera = attempt(pbpr.Camera, eye, target, up, fov)
    if not ok:
        return
    repr(camera)
    if attribute is not None:
        attempt(setattr, camera, attribute, value)
    ok, image = attempt(renderer.render, camera, width, height, effect="normal")
    if ok:
        check_image(image, width, height)


@fuzz_settings(800)
@given(angle=mostly(st.floats(-720, 720), ANY_FLOAT, JUNK),
       aspect=mostly(st.floats(0.25, 4), ANY_FLOAT, JUNK),
       axis=mostly(st.sampled_from(["x", "y", "z"]), st.sampled_from(["X", "", "xy", "w"]), JUNK),
       elevation=mostly(st.floats(-89, 89), ANY_FLOAT, JUNK),
       distance=mostly(st.none() | st.floats(0.5, 20), ANY_FLOAT, JUNK), fov=FOV,
       which=st.sampled_from(["default", "turntable", "turntable"]))
def test_renderer_cameras(renderer, angle, aspect, axis, elevation, distance, fov, which):
    if which == "default":
        ok, camera = attempt(renderer.default_camera, aspect)
    else:
        ok, camera = attempt(renderer.turntable_camera, angle, aspect, axis, elevation, distance,
                             fov)
    if not ok:
        return
    # A camera the renderer made renders.
    ok, image = attempt(renderer.render, camera, 12, 12, effect="normal")
    assert ok, f"render() refused the camera {which}_camera() returned: {image}"
    check_image(image, 12, 12)


# --- Tests: render, render_aov, pbpr.render, turntable ------------------------

STYLE_NAMES = pbpr.Style.builtin_names()


def style_strategy(files):
    modified = st.builds(lambda name, key, value: (name, key, value),
                         st.sampled_from(STYLE_NAMES), st.sampled_from(STYLE_KEYS), STYLE_VALUE)

    def built(spec):
        style = pbpr.Style(spec[0])
        attempt(style.__setitem__, spec[1], spec[2])
        return style
    return mostly(st.sampled_from(STYLE_NAMES), modified.map(built),
                  path_strategy(files, ["preset.json", "list.json", "broken.json", "image.png"]),
                  weight=3)


@fuzz_settings(1000)
@given(data=st.data(), width=SIZES, height=SIZES,
       effect=mostly(st.sampled_from(["painterly", "normal", "points"]),
                     st.sampled_from(["Painterly", "", "aov"]), JUNK),
       seed=mostly(st.integers(0, 10) | st.none(), EXTREME_INTS, JUNK), overrides=OVERRIDES,
       keyword=mostly(st.none(), st.tuples(STYLE_KEY_TEXT, STYLE_VALUE), weight=3))
def test_render_arguments(renderer, files, data, width, height, effect, seed, overrides, keyword):
    style = data.draw(style_strategy(files), "style")
    camera = renderer.default_camera(1.0)
    kwargs = {} if keyword is None else {keyword[0].replace(".", "__") or "_": keyword[1]}
    ok, image = attempt(renderer.render, camera, width, height, effect=effect, style=style,
                        seed=seed, overrides=overrides, **kwargs)
    if ok:
        check_image(image, width, height)


AOV_SHAPES = {"normal": (3, np.float32), "depth": (None, np.float32), "e1": (3, np.float32),
              "count": (None, np.float32), "color": (3, np.uint8)}


@fuzz_settings(400)
@given(name=mostly(st.sampled_from(list(AOV_SHAPES)), st.text(max_size=6), JUNK), width=SIZES,
       height=SIZES, overrides=OVERRIDES)
def test_render_aov_arguments(renderer, name, width, height, overrides):
    camera = renderer.default_camera(1.0)
    ok, image = attempt(renderer.render_aov, camera, name, width, height, overrides=overrides)
    if ok:
        channels, dtype = AOV_SHAPES[name]
        check_image(image, width, height, None if channels is None else (channels,), dtype)


@fuzz_settings(320)
@given(data=st.data(), width=SIZES, height=SIZES, overrides=OVERRIDES,
       cloud=st.sampled_from([None, "points", "one point", "collinear"]))
def test_front_door_arguments(files, data, width, height, overrides, cloud):
    if cloud is None:
        source = data.draw(path_strategy(files, ["cloud.ply", "bad-header.ply", "cloud.xyz",
                                                 "image.png"]) | st.just("builtin:nothing"),
                           "input")
    else:
        n = {"points": 50, "one point": 1, "collinear": 20}[cloud]
        rng = np.random.default_rng(n)
        points = degenerate_points("collinear" if cloud == "collinear" else "sphere", n, rng)
        source = pbpr.PointCloud(points)
    style = data.draw(style_strategy(files), "style")
    ok, image = attempt(pbpr.render, source, style, width, height, overrides)
    if ok:
        check_image(image, width, height)


@fuzz_settings(320)
@given(frames=mostly(st.integers(1, 2), st.integers(-2, 0), JUNK), width=SIZES, height=SIZES,
       axis=mostly(st.sampled_from(["x", "y", "z"]), st.just("q"), JUNK),
       elevation=mostly(st.floats(-60, 60), ANY_FLOAT), fov=FOV,
       distance=mostly(st.none() | st.floats(1, 10), ANY_FLOAT),
       effect=mostly(st.sampled_from(["painterly", "normal"]), st.just("points"), JUNK),
       seed=mostly(st.integers(0, 5), EXTREME_INTS, JUNK), overrides=OVERRIDES)
def test_turntable_arguments(renderer, frames, width, height, axis, elevation, distance, fov,
                             effect, seed, overrides):
    ok, turn = attempt(pbpr.turntable, renderer, frames, width, height, axis=axis,
                       elevation=elevation, distance=distance, fov=fov, effect=effect,
                       style="default", seed=seed, overrides=overrides)
    if not ok:
        return
    # turntable() checks its arguments at the call: the frames then render.
    ok, image = attempt(next, turn)
    assert ok, f"turntable() took its arguments, its first frame raised: {image!r}"
    check_image(image, width, height)


@fuzz_settings(160)
@given(backend=st.sampled_from([None, "auto", "egl", "osmesa", "glfw", "", "EGL", "vulkan"]) | JUNK,
       after_close=st.sampled_from(["render", "set_point_cloud", "default_camera", "gl_info",
                                    "close"]))
def test_renderer_backend_and_close(backend, after_close, sphere_arrays):
    ok, r = attempt(pbpr.Renderer, backend)
    if not ok:
        return
    cloud = pbpr.PointCloud(sphere_arrays[0][:500])
    r.set_point_cloud(cloud)
    camera = r.default_camera()
    r.close()
    # A closed renderer refuses, it does not crash.
    calls = {"render": lambda: r.render(camera, 8, 8), "set_point_cloud": lambda: r.set_point_cloud(cloud),
             "default_camera": r.default_camera, "gl_info": lambda: r.gl_info, "close": r.close}
    attempt(calls[after_close])


# --- Tests: Style ------------------------------------------------------------

@fuzz_settings(1000)
@given(data=st.data(), key=STYLE_KEY, value=STYLE_VALUE,
       operation=st.sampled_from(["set", "set", "get", "contains", "load"]))
def test_style_arguments(files, data, key, value, operation):
    if operation == "load":
        source = data.draw(st.sampled_from(STYLE_NAMES) | st.text(max_size=8) |
                           path_strategy(files, ["preset.json", "list.json", "broken.json",
                                                 "image.png", "cloud.ply"]), "source")
        ok, style = attempt(pbpr.Style, source)
        if ok:
            assert sorted(style.keys()) == sorted(STYLE_KEYS)
        return
    style = pbpr.Style(data.draw(st.sampled_from(STYLE_NAMES), "name"))
    if operation == "set":
        ok, _ = attempt(style.__setitem__, key, value)
        if ok:
            # A value the style took reads back and survives JSON.
            attempt(style.__getitem__, key, allowed=ALLOWED_ERRORS + (KeyError,))
            assert sorted(style.keys()) == sorted(STYLE_KEYS)
            style.to_json()
    elif operation == "get":
        # A missing key is a KeyError, as for any mapping.
        attempt(style.__getitem__, key, allowed=ALLOWED_ERRORS + (KeyError,))
    else:
        attempt(style.__contains__, key)


# --- Tests: files ------------------------------------------------------------

IMAGE_DTYPES = [np.uint8, np.int8, np.uint16, np.int16, np.uint32, np.int32, np.int64,
                np.float16, np.float32, np.float64, np.bool_, np.complex64]
EXTENSIONS = [".png", ".jpg", ".jpeg", ".bmp", ".webp", ".tiff", ".tif", ".exr", ".hdr", ".pfm",
              ".ppm", ".pgm", ".PNG", ".txt", ".ply", "", "."]
LOSSLESS = (".png", ".tiff", ".tif", ".PNG")


@st.composite
def image_arrays(draw):
    dtype = draw(st.sampled_from(IMAGE_DTYPES[:1] * 3 + IMAGE_DTYPES[8:9] * 2 + IMAGE_DTYPES))
    h, w = draw(st.integers(0, 6)), draw(st.integers(0, 6))
    shape = draw(st.sampled_from([(h, w), (h, w, 3), (h, w, 3), (h, w, 4), (h, w, 1), (h, w, 2),
                                  (h, w, 5), (h, w, 0), (h,), (), (h, w, 3, 1)]))
    if dtype == np.float32 and draw(st.booleans()):
        elements = st.floats(0, 1, width=32)
    else:
        elements = None
    image = draw(hnp.arrays(dtype, shape, elements=elements))
    if draw(st.integers(0, 4)) == 0 and image.ndim >= 2:
        image = np.swapaxes(image, 0, 1)  # not C-contiguous
    return image


@fuzz_settings(1200)
@given(data=st.data(), image=mostly(image_arrays(), JUNK, weight=4), extension=st.sampled_from(EXTENSIONS),
       where=st.sampled_from(["file", "file", "file", "bytes", "pathlib", "other"]))
def test_write_image_arguments(tmp_path_factory, data, image, extension, where):
    d = tmp_path_factory.getbasetemp() / "fuzz-images"
    d.mkdir(exist_ok=True)
    path = d / f"image{extension}"
    if where == "bytes":
        path = bytes(path)
    elif where == "pathlib":
        path = pathlib.Path(path)
    elif where == "other":
        path = data.draw(st.sampled_from([d, d / "missing" / "a.png", str(d) + "/a\0.png",
                                          os.fsdecode(bytes(d) + b"/\xff.png"),
                                          bytes(d) + b"/\xfe.png", "", None, 3]), "path")
    if isinstance(path, (str, bytes, pathlib.Path)) and os.path.exists(path) \
            and os.path.isfile(path):
        os.remove(path)
    ok, _ = attempt(pbpr.write_image, path, image)
    if not ok or where == "other":
        return
    ok, back = attempt(pbpr.read_image, path)
    if not ok:
        return
    h, w = image.shape[:2]
    assert back.shape[:2] == (h, w), f"wrote {image.shape} {image.dtype}, read {back.shape}"
    if image.dtype in (np.uint8, np.uint16) and extension in LOSSLESS:
        assert np.array_equal(back.reshape(image.shape), image), "a lossless format changed values"
    if image.dtype != np.float32 or not image.size or not np.all(np.isfinite(image)):
        return
    if extension in (".tiff", ".tif") and back.dtype == np.float32:
        assert np.array_equal(back.reshape(image.shape), image), "a float32 TIFF changed values"
    if image.min() >= 0 and image.max() <= 1 and image.max() > 0.5 and back.dtype == np.uint8:
        # 0 .. 1 is 0 .. 255 in 8 bits (JPEG's loss is far below half of it).
        assert back.max() > 127, f"values in 0 .. 1 up to {image.max()} came back up to {back.max()}"


@fuzz_settings(320)
@given(data=st.data(), what=st.sampled_from(["read_image", "load"]),
       denoise=st.none() | st.booleans() | st.sampled_from(["statistical", "radius", "x"]) | JUNK)
def test_reading_paths(files, data, what, denoise):
    path = data.draw(path_strategy(files, ["image.png", "cloud.ply", "bad-header.ply",
                                           "cloud.xyz", "preset.json"]), "path")
    if what == "read_image":
        ok, image = attempt(pbpr.read_image, path)
        if ok:
            assert isinstance(image, np.ndarray) and image.ndim in (2, 3)
    else:
        ok, cloud = attempt(pbpr.load, path, denoise)
        if ok:
            assert len(cloud) > 0 and math.isfinite(float(np.abs(cloud.points).max()))
