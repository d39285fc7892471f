"""pbpr.CameraPath and Renderer.render_path: paths from keys and from files
(a file pbpr-batch paths wrote, round trips), the cameras at the keys equal
to the keys (the library's cameraAt), frame counts and times as pbpr-batch
path counts them, errors naming the key, a key frame rendered in Python
the same pixels and the same PNG bytes as pbpr-batch path's frame, and the
default grain (surface on a path's frame, screen in a still)."""

import json
import os
import subprocess

import numpy as np
import pytest

import pbpr
from conftest import count_during

KEYS = [
    {"time": 0.0, "eye": [0.5, 1.6, 3.6], "target": [0, 0.85, 0], "fov": 40},
    {"time": 1.0, "eye": [2.4, 1.2, 2.2], "target": [0, 0.8, 0], "fov": 35},
    {"time": 2.5, "eye": [2.0, 1.0, 0.6], "target": [0, 0.9, 0], "up": [0, 1, 0.1], "fov": 45},
]


@pytest.fixture(scope="module")
def dolly_file(batch, tmp_path_factory):
    """The dolly `pbpr-batch paths` writes for builtin:scene (two keys, 4 s, constant speed)."""
    out = tmp_path_factory.mktemp("paths") / "dolly.json"
    subprocess.run([batch, "paths", "dolly", "builtin:scene", "-o", str(out)], check=True,
                   capture_output=True)
    return out


def assert_camera_is_key(camera, key):
    np.testing.assert_array_equal(camera.eye, key["eye"])
    np.testing.assert_array_equal(camera.target, key["target"])
    up = np.asarray(key.get("up", [0, 1, 0]), float)
    np.testing.assert_allclose(camera.up, up / np.linalg.norm(up), rtol=1e-6)
    assert camera.fov == pytest.approx(key["fov"], rel=1e-6)


def test_a_path_from_dicts_and_from_keys_is_the_same_path():
    from_dicts = pbpr.CameraPath(KEYS, speed="constant", ease=(0.1, 0.3))
    from_keys = pbpr.CameraPath(
        [pbpr.CameraKey(k["eye"], k["target"], k.get("up", (0, 1, 0)), k["fov"], k["time"])
         for k in KEYS], speed="constant", ease=(0.1, 0.3))
    assert from_dicts.to_json() == from_keys.to_json()
    assert len(from_dicts) == 3 and from_dicts.duration == 2.5
    assert from_dicts.interpolation == "centripetal" and from_dicts.speed == "constant"
    assert from_dicts.ease == (0.1, 0.3) and from_dicts.style is None
    assert [k.time for k in from_dicts.keys] == [0.0, 1.0, 2.5]
    assert from_dicts.keys[2].up == (0.0, 1.0, 0.1)


def test_times_left_out_are_spread_as_a_path_file_spreads_them():
    untimed = [{k: v for k, v in key.items() if k != "time"} for key in KEYS]
    untimed[2]["time"] = 3.0
    path = pbpr.CameraPath(untimed)
    assert [k.time for k in path.keys] == [0.0, 1.5, 3.0]
    from_file = pbpr.CameraPath.from_json({"keys": untimed})
    assert from_file.to_json() == path.to_json()
    assert pbpr.CameraKey((0, 0, 3), (0, 0, 0)).time is None


def test_the_cameras_at_the_keys_are_the_keys():
    for speed in ("keyed", "constant"):
        for interpolation in ("centripetal", "linear"):
            path = pbpr.CameraPath(KEYS, interpolation=interpolation, speed=speed)
            for key in (KEYS[0], KEYS[-1]):
                assert_camera_is_key(path.camera_at(key["time"]), key)
    # Keyed speed reaches every key at its time; between keys, something else.
    keyed = pbpr.CameraPath(KEYS)
    assert_camera_is_key(keyed.camera_at(1.0), KEYS[1])
    between = keyed.camera_at(0.5)
    assert between.eye != tuple(KEYS[0]["eye"]) and between.eye != tuple(KEYS[1]["eye"])
    # Times beyond the path are clamped to its ends.
    assert_camera_is_key(keyed.camera_at(-3), KEYS[0])
    assert_camera_is_key(keyed.camera_at(99), KEYS[-1])


def test_frame_counts_and_times_follow_pbpr_batch_path(dolly_file):
    path = pbpr.CameraPath.load(dolly_file)
    assert path.duration == 4.0
    assert path.frame_count(24) == 96                      # the path's 4 s at 24 fps
    assert path.frame_count(24, duration=2) == 48          # --duration 2: spread over 48
    assert path.frame_count(24, frames=5) == 5             # --frames 5
    assert path.frame_count(0.1) == 1                      # at least one
    assert path.frame_time(0, 5) == 0.0 and path.frame_time(4, 5) == 4.0
    assert path.frame_time(2, 5) == 2.0
    cameras = path.cameras(24, frames=5)
    assert len(cameras) == 5
    keys = path.to_dict()["keys"]
    assert_camera_is_key(cameras[0], keys[0])
    assert_camera_is_key(cameras[-1], keys[-1])
    middle = path.camera_at(path.frame_time(2, 5))
    assert cameras[2].eye == middle.eye and cameras[2].fov == middle.fov
    assert len(path.cameras(12)) == 48


def test_a_file_pbpr_batch_wrote_round_trips(dolly_file, tmp_path):
    path = pbpr.CameraPath.load(dolly_file)
    assert dolly_file.read_text() == path.to_json()      # the library's writer both ways
    assert path.speed == "constant" and path.ease == (0.2, 0.2) and len(path) == 2
    copy = tmp_path / "copy.json"
    path.save(copy)
    assert copy.read_bytes() == dolly_file.read_bytes()
    assert pbpr.CameraPath.from_json(json.loads(dolly_file.read_text())).to_json() == path.to_json()
    assert pbpr.CameraPath.from_json(path.to_json()).to_dict() == path.to_dict()
    # A path's style travels with it.
    styled = pbpr.CameraPath(KEYS, style={"painterly": {"layers": 2}})
    assert pbpr.CameraPath.from_json(styled.to_json()).style == {"painterly": {"layers": 2}}
    assert pbpr.CameraPath(KEYS, style="sketch").style == "sketch"


@pytest.mark.parametrize("keys, message", [
    ([], "a camera path needs at least one key"),
    ([KEYS[0], dict(KEYS[1], time=0.0)], r"key 1: its time \(0\.000000 s\) must be after key 0"),
    ([KEYS[0], dict(KEYS[1], eye=KEYS[1]["target"])], "key 1: eye and target are the same point"),
    ([KEYS[0], KEYS[1], dict(KEYS[2], up=[-4, -0.2, -1.2])],
     "key 2: up must not be zero or parallel to the view direction"),
    ([KEYS[0], dict(KEYS[1], eye=[0, float("nan"), 1])], "key 1: eye: expected finite numbers"),
    ([KEYS[0], dict(KEYS[1], fov=180)], r"key 1: fov: expected degrees in \(0, 180\)"),
    ([KEYS[0], {"eye": [0, 0, 3]}], "key 1: needs an eye and a target"),
    ([dict(KEYS[0], zoom=2)], "key 0: unknown member 'zoom'"),
])
def test_a_bad_key_is_a_value_error_naming_it(keys, message):
    with pytest.raises(ValueError, match=message):
        pbpr.CameraPath(keys)


def test_other_errors_name_the_argument(tmp_path):
    with pytest.raises(TypeError, match="key 1: expected a pbpr.CameraKey or a dict, got int"):
        pbpr.CameraPath([KEYS[0], 3])
    with pytest.raises(TypeError, match="keys: expected a list"):
        pbpr.CameraPath(KEYS[0])
    with pytest.raises(TypeError, match="key 0: eye: expected three numbers"):
        pbpr.CameraPath([dict(KEYS[0], eye="far")])
    with pytest.raises(ValueError, match="interpolation must be centripetal or linear"):
        pbpr.CameraPath(KEYS, interpolation="cubic")
    with pytest.raises(ValueError, match="ease applies to speed \"constant\" only"):
        pbpr.CameraPath(KEYS, ease=0.3)
    with pytest.raises(ValueError, match="ease: in and out"):
        pbpr.CameraPath(KEYS, speed="constant", ease=(0.7, 0.7))
    path = pbpr.CameraPath(KEYS)
    with pytest.raises(ValueError, match="fps must be above 0"):
        path.frame_count(0)
    with pytest.raises(ValueError, match="frames must be at least 1"):
        path.cameras(24, frames=0)
    with pytest.raises(ValueError, match="duration must be above 0 seconds"):
        path.frame_count(24, duration=-1)
    with pytest.raises(ValueError, match="not both"):
        path.frame_count(24, frames=3, duration=1)
    with pytest.raises(ValueError, match="camera path: key 1: its time"):
        pbpr.CameraPath.from_json({"keys": [KEYS[0], dict(KEYS[1], time=-1)]})
    with pytest.raises(FileNotFoundError, match="cannot open the camera path file"):
        pbpr.CameraPath.load(tmp_path / "missing.json")
    bad = tmp_path / "bad.json"
    bad.write_text('{"keys": [{"eye": [0, 0, 1], "target": [0, 0, 1]}]}')
    with pytest.raises(pbpr.Error, match="bad.json: key 0: "):
        pbpr.CameraPath.load(bad)


@pytest.fixture(scope="module")
def scene_renderer():
    r = pbpr.Renderer()
    r.set_point_cloud(pbpr.load("builtin:scene"))
    return r


W, H, FRAMES = 96, 72, 5


def test_a_key_frame_is_pbpr_batch_paths_frame(scene_renderer, dolly_file, batch, tmp_path):
    # The dolly's last frame (its last key). What must agree for the same
    # pixels: the cloud (builtin:scene, loaded by the same loader, no
    # denoising), the size, the style with its post steps (the file's: the
    # dolly names film, whose sizes both take from frame 0, not from the
    # range's first frame), the seed (pbpr-batch's default
    # is the style's, Python's 1: both given), the frame count (it sets the
    # frame's time: frameTime(4, 5), the last key) and the backend (EGL and
    # OSMesa may round differently). Then the same library code draws the
    # frame from the same camera, so the pixels are equal, not merely
    # close, and render_path's PNG is pbpr-batch's byte for byte.
    last = FRAMES - 1
    out = tmp_path / "batch"
    subprocess.run([batch, "path", "builtin:scene", "--camera-path", str(dolly_file), "-o",
                    str(out), "--frames", str(FRAMES), "--frames-range", f"{last}:{FRAMES}",
                    "--width", str(W), "--height", str(H), "--seed", "7",
                    "--backend", scene_renderer.backend, "--quiet"], check=True,
                   capture_output=True)
    expected_file = out / f"frame_{last:04d}.png"
    path = pbpr.CameraPath.load(dolly_file)
    frames = scene_renderer.render_path(path, frames=FRAMES, frame_range=(last, FRAMES),
                                        width=W, height=H, seed=7)
    assert len(frames) == 1 and frames.frames == [last] and frames.total == FRAMES
    (image,) = list(frames)
    assert image.shape == (H, W, 3) and image.dtype == np.uint8
    np.testing.assert_array_equal(image, pbpr.read_image(expected_file))
    # The same frame written to a folder: pbpr-batch's name and bytes.
    written = scene_renderer.render_path(path, frames=FRAMES, frame_range=(last, FRAMES),
                                         width=W, height=H, seed=7, output_dir=tmp_path / "py")
    assert [os.path.basename(f) for f in written] == [expected_file.name]
    with open(written[0], "rb") as f:
        assert f.read() == expected_file.read_bytes()


def test_a_path_frame_has_the_surface_grain_and_a_still_the_screen_grain(scene_renderer):
    # The default grain space, auto, is surface on a frame of a path and
    # screen in a still (render), as in pbpr-batch; one written out is kept.
    path = pbpr.CameraPath(KEYS)
    camera = path.camera_at(path.frame_time(2, 5))
    size = dict(width=48, height=36, seed=7)
    (frame,) = list(scene_renderer.render_path(path, frames=5, frame_range=(2, 3), **size))
    surface = {"painterly.post.grain_space": "surface"}
    screen = {"painterly.post.grain_space": "screen"}
    np.testing.assert_array_equal(frame, scene_renderer.render(camera, overrides=surface, **size))
    still = scene_renderer.render(camera, **size)
    np.testing.assert_array_equal(still, scene_renderer.render(camera, overrides=screen, **size))
    assert not np.array_equal(frame, still)
    (kept,) = list(scene_renderer.render_path(path, frames=5, frame_range=(2, 3),
                                              overrides=screen, **size))
    np.testing.assert_array_equal(kept, still)
    # pbpr.turntable's frames are a sequence's too, as in pbpr-batch turntable.
    turn = list(pbpr.turntable(scene_renderer, 4, **size))[1]
    side = scene_renderer.turntable_camera(90.0, 48 / 36)
    np.testing.assert_array_equal(turn, scene_renderer.render(side, overrides=surface, **size))


def test_render_path_yields_frames_one_at_a_time_with_progress(scene_renderer):
    path = pbpr.CameraPath(KEYS)
    calls = []
    frames = scene_renderer.render_path(path, fps=2, width=32, height=24,
                                        progress=lambda f, n: calls.append((f, n)))
    assert len(frames) == frames.total == 5 and calls == []  # nothing drawn before next()
    first = next(frames)
    assert first.shape == (24, 32, 3) and calls == [(0, 5)]
    rest = list(frames)
    assert len(rest) == 4 and calls == [(f, 5) for f in range(5)]
    # Frames of a moving camera differ; a frame depends only on its inputs.
    assert np.abs(first.astype(int) - rest[-1]).mean() > 1
    again = scene_renderer.render_path(path, fps=2, width=32, height=24, frame_range=(4, 9))
    np.testing.assert_array_equal(next(again), rest[-1])


def test_a_progress_callback_that_raises_stops_the_render(scene_renderer, tmp_path):
    path = pbpr.CameraPath(KEYS)

    def stop_after_second(frame, count):
        if frame == 1:
            raise KeyboardInterrupt("enough")

    out = tmp_path / "frames"
    with pytest.raises(KeyboardInterrupt, match="enough"):
        scene_renderer.render_path(path, frames=4, width=32, height=24, output_dir=out,
                                   progress=stop_after_second)
    # Frames 0 and 1 were written whole before the callback stopped it; no
    # other file (no temporary one) is left.
    assert sorted(os.listdir(out)) == ["frame_0000.png", "frame_0001.png"]
    assert pbpr.read_image(out / "frame_0001.png").shape == (24, 32, 3)


def test_render_path_checks_its_arguments_before_any_frame(scene_renderer, tmp_path):
    path = pbpr.CameraPath(KEYS)
    with pytest.raises(TypeError, match="path: expected a pbpr.CameraPath"):
        scene_renderer.render_path(KEYS)
    with pytest.raises(TypeError, match="progress: expected a callable"):
        scene_renderer.render_path(path, progress=3)
    with pytest.raises(ValueError, match=r"frame_range \(9, 12\) holds no frame of 0..4"):
        scene_renderer.render_path(path, frames=5, frame_range=(9, 12))
    with pytest.raises(ValueError, match="frames must be at least 1"):
        scene_renderer.render_path(path, frames=0)
    with pytest.raises(ValueError, match="unknown effect"):
        scene_renderer.render_path(path, effect="oil")
    # A camera the renderer would refuse (the eye on its target between
    # keys) is refused at the call, naming the frame.
    through = pbpr.CameraPath([{"eye": [0, 0.8, 3], "target": [0, 0.8, 0]},
                               {"eye": [0, 0.8, -3], "target": [0, 0.8, 0]}],
                              interpolation="linear")
    with pytest.raises(ValueError, match=r"frame 1 \(0\.500000 s\)"):
        scene_renderer.render_path(through, frames=3, width=32, height=24,
                                   output_dir=tmp_path / "none")
    assert not (tmp_path / "none").exists()


def test_first_frame_sizes_come_from_the_paths_frame_0_whatever_the_range(scene_renderer):
    # size_unit first_frame (the film style): frame 2 alone is frame 2 of
    # the whole path, drawn with frame 0's world size, not with a still's
    # at its own camera (nearer than frame 0's: smaller strokes).
    path = pbpr.CameraPath(KEYS)
    size = dict(width=48, height=36, seed=7, style="film")
    whole = list(scene_renderer.render_path(path, frames=5, **size))
    (alone,) = list(scene_renderer.render_path(path, frames=5, frame_range=(2, 3), **size))
    np.testing.assert_array_equal(alone, whole[2])
    surface = {"painterly.post.grain_space": "surface"}
    first = scene_renderer.render(path.camera_at(path.frame_time(0, 5)), overrides=surface, **size)
    np.testing.assert_array_equal(whole[0], first)
    own = scene_renderer.render(path.camera_at(path.frame_time(2, 5)), overrides=surface, **size)
    assert not np.array_equal(alone, own)


def test_the_paths_style_is_in_force_unless_style_is_given(scene_renderer):
    sketch = pbpr.CameraPath(KEYS, style="sketch")
    plain = pbpr.CameraPath(KEYS)
    size = dict(frames=2, frame_range=(1, 2), width=48, height=36)
    own = next(scene_renderer.render_path(sketch, **size))
    named = next(scene_renderer.render_path(plain, style="sketch", **size))
    np.testing.assert_array_equal(own, named)
    default = next(scene_renderer.render_path(plain, **size))
    assert np.abs(own.astype(int) - default).mean() > 1
    np.testing.assert_array_equal(default,
                                  next(scene_renderer.render_path(sketch, style="default", **size)))


def test_a_thread_counts_while_path_frames_render(scene_renderer, tmp_path):
    # The GIL is released while each frame is drawn and while it is written.
    path = pbpr.CameraPath(KEYS)
    seconds, during = count_during(lambda: scene_renderer.render_path(
        path, frames=2, width=128, height=96, style="impasto", output_dir=tmp_path / "gil"))
    # Held for the frames, the counter would stand still (give or take a
    # switch interval, 5 ms, at each end): it runs through them.
    assert seconds > 0.02
    assert during > 1000, (during, seconds)
