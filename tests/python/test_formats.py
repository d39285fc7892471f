"""pbpr.formats(): the format table load() dispatches through, as pbpr-batch formats prints it."""

import os

import pytest

import pbpr


def test_formats_lists_each_format_once_with_its_readers():
    rows = pbpr.formats()
    names = [r["name"] for r in rows]
    assert len(names) == len(set(names))
    assert {"ply", "pcd", "las", "laz", "e57", "ptx", "obj", "conf", "text"} <= set(names)
    ply = next(r for r in rows if r["name"] == "ply")
    assert ply["extensions"] == [".ply"]
    assert ply["readers"] == ["pbpr", "pcl"]
    assert ply["reads"] and ply["writes"]
    laz = next(r for r in rows if r["name"] == "laz")
    assert laz["reads"] and laz["readers"] == ["pbpr"]
    assert laz["extensions"] == [".laz"]
    e57 = next(r for r in rows if r["name"] == "e57")
    assert e57["reads"] and e57["readers"] == ["pbpr"]
    assert "scans" in e57["yields"] and "grids" in e57["yields"]
    for r in rows:
        assert r["signature"], r["name"]
        assert "points" in r["yields"], r["name"]


def test_load_reads_an_e57_file_scan_by_scan():
    path = os.path.join(os.environ.get("PBPR_DATA_DIR", ""), "e57", "bunnyDouble.e57")
    if not os.path.exists(path):
        pytest.skip("shared data not found (PBPR_DATA_DIR/e57/bunnyDouble.e57)")
    cloud = pbpr.load(path)
    assert len(cloud) == 30571  # the XML's recordCount
    lo, hi = cloud.bounds
    assert abs(lo[0] - -0.094689) < 1e-6 and abs(hi[1] - 0.187321) < 1e-6
