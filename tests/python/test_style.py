"""pbpr.Style: loading presets, item access through the library's rules."""

import json

import pytest

import pbpr


def test_builtin_styles_load_with_item_access():
    names = pbpr.Style.builtin_names()
    assert "default" in names and "impasto" in names
    style = pbpr.Style.load("impasto")
    assert style.name == "impasto"
    assert isinstance(style["painterly.layers"], int)
    assert isinstance(style["painterly"], dict)  # a group gives its dict
    assert "painterly.post.saturation" in style.keys()
    assert "painterly.layers" in style and "painterly.bogus" not in style
    with pytest.raises(KeyError, match="painterly.bogus"):
        style["painterly.bogus"]


def test_setting_keys_uses_set_rules():
    style = pbpr.Style()
    style["painterly.layers"] = 3
    style["painterly.brush"] = "round"
    style["painterly.post.canvas_grain"] = False
    assert style["painterly.layers"] == 3
    assert style["painterly.brush"] == "round"
    assert style["painterly.post.canvas_grain"] is False
    with pytest.raises(ValueError, match="painterly.layers"):
        style["painterly.layers"] = 99  # out of range: the style is left as it was
    assert style["painterly.layers"] == 3
    with pytest.raises(ValueError, match="unknown key"):
        style["painterly.bogus"] = 1


def test_a_style_file_and_its_json(tmp_path):
    style = pbpr.Style.load("watercolour")
    style["painterly.stroke_size"] = 9.5
    path = tmp_path / "mine.json"
    path.write_text(style.to_json())
    again = pbpr.Style.load(str(path))
    assert again["painterly.stroke_size"] == 9.5
    assert json.loads(again.to_json()) == json.loads(style.to_json())
    path.write_text("{not json")
    with pytest.raises(RuntimeError, match="mine.json"):
        pbpr.Style.load(str(path))
