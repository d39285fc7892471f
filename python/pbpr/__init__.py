"""libpbpr from Python: point clouds from numpy arrays or files, painterly
renders back as numpy images (docs/python.md).

    import pbpr
    image = pbpr.render("scan.ply", style="impasto", width=800, height=600)  # 600 x 800 x 3 uint8

and the full API, for cameras, AOVs and several frames of one cloud:

    import numpy as np, pbpr
    cloud = pbpr.PointCloud(points, colors)        # N x 3 float, N x 3 uint8
    r = pbpr.Renderer()                            # headless: EGL, else OSMesa
    r.set_point_cloud(cloud)
    image = r.render(r.default_camera(4 / 3), 640, 480, style="impasto")  # 480 x 640 x 3 uint8

and camera paths (docs/camera-paths.md) rendered as pbpr-batch path renders them:

    path = pbpr.CameraPath.load("dolly.json")      # or CameraPath([{"eye": ..., "target": ...}])
    for frame in r.render_path(path, fps=24, width=640, height=480):
        ...                                        # 480 x 640 x 3 uint8, one at a time

The compiled part is pbpr._pbpr; this file adds turntable().
"""

import operator

from ._pbpr import (Camera, CameraKey, CameraPath, ContextError, Error, GlError, PathFrames,
                    PointCloud, Renderer, Style, __version__, formats, load, read_image,
                    release_shared_renderer, render, write_image)

__all__ = [
    "Camera", "CameraKey", "CameraPath", "ContextError", "Error", "GlError", "PathFrames",
    "PointCloud", "Renderer", "Style", "formats", "load", "read_image", "release_shared_renderer",
    "render", "turntable", "write_image", "__version__"
]


def turntable(renderer, frames=36, width=512, height=512, *, axis="up", elevation=15.0,
              distance=None, fov=40.0, effect="painterly", style="default", seed=1,
              overrides=None, **kwargs):
    """The frames of a turn round the renderer's cloud, as pbpr-batch turntable
    renders them: a generator of `frames` images (H x W x 3 uint8 RGB), frame f
    seen from 360 f / frames degrees about `axis` ("up": the renderer's
    up_axis, +y but for a Gaussian splat capture; or "x", "y", "z"), `elevation`
    degrees above the turn's plane, at `distance` (None: framing the cloud).
    effect, style, seed, overrides and keywords as Renderer.render.

    The arguments are checked here, before the first frame: a bad one raises
    at the call (TypeError, ValueError, as Renderer.render would), not at the
    first next().
    """
    if not isinstance(renderer, Renderer):
        raise TypeError(f"renderer: expected a pbpr.Renderer, got {type(renderer).__name__}")
    if isinstance(frames, bool) or not hasattr(frames, "__index__"):
        raise TypeError(f"frames: expected an integer, got {type(frames).__name__}")
    frames = operator.index(frames)
    if frames < 1:
        raise ValueError(f"frames must be an integer of at least 1, got {frames!r}")
    if not isinstance(effect, str):
        raise TypeError(f"effect: expected a str, got {type(effect).__name__}")
    if effect not in ("painterly", "normal"):
        raise ValueError(f"turntable effect must be painterly or normal, got {effect!r}")
    # Size, style, seed, overrides and keywords as render() checks them; and
    # that the renderer has a cloud.
    renderer._check_render(width, height, effect=effect, style=style, seed=seed,
                           overrides=overrides, **kwargs)
    if not isinstance(style, Style):
        style = Style.load(style)  # once, not per frame
    aspect = width / height
    # The first camera checks axis, elevation, distance and fov now.
    renderer.turntable_camera(0.0, aspect, axis, elevation, distance, fov)

    def frames_of_the_turn():
        for f in range(frames):
            camera = renderer.turntable_camera(360.0 * f / frames, aspect, axis, elevation,
                                               distance, fov)
            # A frame of a sequence: the style's grain space auto is surface.
            yield renderer._render_sequence_frame(camera, width, height, effect=effect,
                                                  style=style, seed=seed, overrides=overrides,
                                                  **kwargs)

    return frames_of_the_turn()
