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
    assert laz["reads"] and laz["readers"] == ["pbpr"]
    assert laz["extensions"] == [".laz"]
    e57 = next(r for r in rows if r["name"] == "e57")
    assert not e57["reads"] and e57["readers"] == []
    for r in rows:
        assert r["signature"], r["name"]
        assert "points" in r["yields"], r["name"]
