"""The sprite book without GL: the part table, the compiled expansion against its numpy form, flipbook clocks."""
from __future__ import annotations

import math

import numpy as np
import pytest

from popecs.render.components import KIND_CODES
from popecs.render.sprite_book import (
    Composite,
    Flipbook,
    Part,
    SpriteBook,
    expand_parts,
    expand_parts_reference,
    kind_turns,
)


def test_the_compiled_expansion_writes_the_numpy_rows():
    book = SpriteBook()
    book.add(Composite((Part("circle", scale=0.9), Part("polygon", offset=(1.3, 0.2), scale=0.4, sides=5, angle=0.3,
                                                          color=(1.0, 0.0, 0.0, 1.0)))))
    book.add(Composite((Part("line", start=(0.1, -0.5), end=(1.5, 0.4), width=0.1, color=(0.5, 0.5, 0.5)),)))
    book.add(Composite((Part("ring", width=0.05), Part("circle", offset=(-1, 0), scale=0.2), Part("ring"))))
    rng = np.random.default_rng(3)
    n = 500
    layer = rng.integers(0, 3, n)
    pos, size = rng.uniform(-50, 50, (n, 2)), rng.uniform(0.1, 2.0, n)
    rot, colors = rng.uniform(-7, 7, n), rng.uniform(0, 1, (n, 4)).astype(np.float32)
    table = book.part_table()
    total = int(table.count[layer].sum())
    a, b = np.full((total, 12), np.nan, np.float32), np.full((total, 12), np.nan, np.float32)
    assert expand_parts(table, layer, pos, size, rot, colors, a) == total
    assert expand_parts_reference(table, layer, pos, size, rot, colors, b) == total
    np.testing.assert_allclose(a, b, rtol=1e-6, atol=1e-5)
    # body 0's rows: its parts in order, the untinted ones in their own colour
    first = int(table.count[layer[0]])
    assert a[:first, 9].tolist() == table.shape[table.start[layer[0]]:][:first].tolist()
    with pytest.raises(ValueError, match="the parts need"):
        expand_parts(table, layer, pos, size, rot, colors, a[:-1])
    assert expand_parts(table, layer[:0], pos[:0], size[:0], rot[:0], colors[:0], a) == 0


def test_part_placement_and_reach():
    line = Part("line", start=(0.0, 0.0), end=(0.0, 2.0), width=0.2)
    assert line.placement() == pytest.approx((0.0, 1.0, 1.1, 0.1, math.pi / 2))
    assert Composite((Part("circle"), Part("circle", offset=(2.0, 0.0), scale=0.5))).reach() == pytest.approx(2.5)


def test_flipbook_clock_and_default_turns():
    book = Flipbook("x.png", (32, 32), frames=3, fps=4.0, first=2)
    assert book.frame_at(np.array([0.0, 0.24, 0.26, 0.74, 0.76, -1.0]), 8).tolist() == [2, 2, 3, 4, 2, 2]
    kind = np.array([KIND_CODES[k] for k in ("circle", "polygon", "composite", "image", "bubble", "polygon")])
    assert kind_turns(kind, np.array([-1, -1, -1, 1, -1, 0])).tolist() == [0, 1, 1, 1, 0, 0]


def test_parts_and_flipbooks_refuse_bad_values():
    with pytest.raises(ValueError, match="shape must be one of"):
        Part("star")
    with pytest.raises(ValueError, match="at least 3 sides"):
        Part("polygon", sides=2)
    with pytest.raises(ValueError, match="start != end"):
        Part("line", start=(1, 1), end=(1, 1))
    with pytest.raises(ValueError, match="at least one part"):
        Composite(())
    with pytest.raises(ValueError, match="does not divide"):
        Flipbook("x.png", (24, 32)).grid((128, 64))
    with pytest.raises(ValueError, match="fps"):
        Flipbook("x.png", (32, 32), fps=0.0).grid((128, 64))
    with pytest.raises(ValueError, match="do not fit"):
        Flipbook("x.png", (32, 32), frames=9).grid((128, 64))
    assert Flipbook("x.png", (32, 32)).grid((128, 64)) == (4, 2, 32, 32)
    with pytest.raises(ValueError, match="ring width"):
        SpriteBook().add(0.0)

