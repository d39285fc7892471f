"""Renderers survive the interpreter's shutdown in any thread: a script whose
daemon threads are rendering (their own Renderer, pbpr.render's shared one)
or making and dropping renderers when the main thread ends exits 0, without "terminate called"
(SIGABRT) or a SIGSEGV. Each run is a fresh interpreter; eight, four at a
time, since a crash shows in some runs only."""

import concurrent.futures
import os
import subprocess
import sys

CHILD = r"""
import threading
import numpy as np
import pbpr

cloud = pbpr.PointCloud(np.random.default_rng(1).normal(size=(3000, 3)))
rendering = threading.Barrier(4)

def own_renderer():
    r = pbpr.Renderer()
    r.set_point_cloud(cloud)
    camera = r.default_camera()
    rendering.wait()
    while True:
        r.render(camera, 64, 64, effect="normal")

def front_door():
    pbpr.render(cloud, width=64, height=64)
    rendering.wait()
    while True:
        pbpr.render(cloud, width=64, height=64)

def renderers_made_and_dropped():
    rendering.wait()
    while True:
        r = pbpr.Renderer()
        r.set_point_cloud(cloud)
        del r  # closed by its destructor
        pbpr.release_shared_renderer()

for work in (own_renderer, front_door, renderers_made_and_dropped):
    threading.Thread(target=work, daemon=True).start()
rendering.wait()  # the threads render from now on; the interpreter exits
"""

RUNS = 8


def run_child(_):
    done = subprocess.run([sys.executable, "-c", CHILD], env=dict(os.environ),
                          capture_output=True, timeout=120)
    return done.returncode, done.stderr.decode(errors="replace")


def test_daemon_threads_inside_render_at_exit():
    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        results = list(pool.map(run_child, range(RUNS)))
    failures = [(code, err[-300:]) for code, err in results
                if code != 0 or "terminate called" in err]
    assert not failures, f"{len(failures)} of {RUNS} runs failed: {failures[:3]}"


FORKING = r"""
import os, signal, sys, threading, time
import numpy as np
import pbpr

r = pbpr.Renderer()
r.set_point_cloud(pbpr.PointCloud(np.random.default_rng(1).normal(size=(3000, 3))))
camera = r.default_camera()
rendering = threading.Event()

def render_on():
    rendering.set()
    while True:
        r.render(camera, 128, 128, effect="normal")

threading.Thread(target=render_on, daemon=True).start()
rendering.wait()
time.sleep(0.1)
child = os.fork()
if child == 0:
    sys.exit(0)  # the child's interpreter exits: its exit hook runs
for _ in range(400):
    pid, status = os.waitpid(child, os.WNOHANG)
    if pid:
        sys.exit(os.waitstatus_to_exitcode(status))
    time.sleep(0.05)
os.kill(child, signal.SIGKILL)
sys.exit("the forked child did not exit in 20 s")
"""


def test_a_child_forked_while_another_thread_renders_exits():
    # The parent's call in flight is not the child's: its exit waits for nothing.
    done = subprocess.run([sys.executable, "-c", FORKING], env=dict(os.environ),
                          capture_output=True, timeout=120)
    assert done.returncode == 0, done.stderr.decode(errors="replace")[-500:]
