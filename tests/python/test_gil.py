"""The GIL is released while the library works: a Python thread runs on."""

import threading

import pbpr
from conftest import count_during


def test_a_thread_counts_while_a_frame_renders(renderer):
    camera = renderer.default_camera(1.0)
    renderer.render(camera, 256, 256)  # warm: shaders compiled
    seconds, during = count_during(lambda: renderer.render(camera, 256, 256, style="impasto"))
    # With the GIL held for the whole frame the counter would stand still
    # (give or take one switch interval, 5 ms, at either end). It runs
    # through the frame: at least a few thousand increments.
    assert seconds > 0.02
    assert during > 1000, (during, seconds)


def test_two_threads_share_a_renderer_one_call_at_a_time(renderer):
    camera = renderer.default_camera(1.0)
    expected = renderer.render(camera, 96, 96)
    results = []

    def work():
        results.append(renderer.render(camera, 96, 96))

    threads = [threading.Thread(target=work) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(results) == 2
    assert all((r == expected).all() for r in results)
