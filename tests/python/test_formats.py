"""pbpr.formats(): the format table load() dispatches through, as pbpr-batch formats prints it."""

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
    assert not laz["reads"] and laz["readers"] == []
    for r in rows:
        assert r["signature"], r["name"]
        assert "points" in r["yields"], r["name"]
