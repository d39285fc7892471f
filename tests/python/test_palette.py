"""A palette from a painting in Python: the keyword palette_from (pbpr-batch's
--palette-from), the style keys painterly.palette.* in a Style and as
overrides, and their errors."""

import numpy as np
import pytest

import pbpr

W, H = 96, 96


def test_palette_from_changes_the_painting_and_strength_zero_does_not(sphere_ply):
    plain = pbpr.render(sphere_ply, "default", W, H)
    pulled = pbpr.render(sphere_ply, "default", W, H, palette_from="harvest")
    assert np.abs(pulled.astype(int) - plain).mean() > 1.0
    # The same as the style keys the keyword stands for (strength 0.75 on a
    # style without a palette).
    keyed = pbpr.render(sphere_ply, "default", W, H, painterly__palette__image="harvest",
                        painterly__palette__strength=0.75)
    np.testing.assert_array_equal(pulled, keyed)
    # Strength 0 is no palette at all, byte for byte.
    off = pbpr.render(sphere_ply, "default", W, H,
                      overrides={"painterly.palette.image": "harvest",
                                 "painterly.palette.strength": 0})
    np.testing.assert_array_equal(off, plain)


def test_palette_keys_in_a_style():
    style = pbpr.Style("nocturne")
    assert style["painterly.palette.image"] == "nocturne"
    assert style["painterly.palette.colors"] == 8
    assert style["painterly.palette.keep_value"] is True
    style["painterly.palette.strength"] = 0.25
    assert style["painterly.palette.strength"] == 0.25


def test_palette_errors(tmp_path):
    with pytest.raises(RuntimeError, match="no-such-painting.png: no such file"):
        pbpr.render("builtin:sphere", width=W, height=H,
                    palette_from=tmp_path / "no-such-painting.png")
    empty = tmp_path / "empty.png"
    empty.write_bytes(b"")
    with pytest.raises(RuntimeError, match="empty file"):
        pbpr.render("builtin:sphere", width=W, height=H, palette_from=empty)
    with pytest.raises(ValueError, match=r"painterly.palette.colors must be 1..32"):
        pbpr.render("builtin:sphere", width=W, height=H, palette_from="harvest",
                    painterly__palette__colors=0)
    with pytest.raises(ValueError, match="painterly.palette.strength"):
        pbpr.render("builtin:sphere", width=W, height=H, painterly__palette__strength=1.5)
