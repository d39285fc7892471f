"""docs/python.md's example, run: its ```python cells in order, in one
namespace, in a scratch folder. Run as a script it writes the page's
picture: python3 tests/python/test_docs_example.py docs/images"""

import os
import pathlib
import re
import sys

PAGE = pathlib.Path(__file__).resolve().parents[2] / "docs" / "python.md"


def run_page(folder):
    cells = re.findall(r"```python\n(.*?)```", PAGE.read_text(), re.S)
    assert len(cells) >= 3, f"{PAGE}: no example cells"
    here = os.getcwd()
    os.chdir(folder)
    try:
        namespace = {}
        for cell in cells:
            exec(compile(cell, str(PAGE), "exec"), namespace)
    finally:
        os.chdir(here)
    return namespace


def test_the_docs_example_runs(tmp_path):
    import pbpr
    ns = run_page(tmp_path)
    assert len(ns["cloud"]) == 150000
    picture = pbpr.read_image(tmp_path / "python-example.png")
    assert picture.shape == (384, 1024, 3)
    assert ns["image"].shape == (384, 512, 3)
    # The camera path cells: the path file, the frames in memory and on disk.
    assert pbpr.CameraPath.load(tmp_path / "fly.json").to_json() == ns["fly"].to_json()
    assert ns["done"] == [0, 1, 2, 3]
    assert [os.path.basename(f) for f in ns["files"]] == [f"frame_{f:04d}.png" for f in range(4)]
    assert pbpr.read_image(tmp_path / "fly" / "frame_0003.png").shape == (192, 256, 3)


if __name__ == "__main__":
    out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    run_page(out)
    print(out / "python-example.png")
