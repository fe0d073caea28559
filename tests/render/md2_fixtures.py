"""A small synthetic MD2 model for the render tests: a box that leans over between frames."""
from __future__ import annotations

import numpy as np

from popecs.md2.builder import build_model

BOX_TRIANGLES = np.array([
    [0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7],   # bottom, top
    [0, 1, 5], [0, 5, 4], [1, 2, 6], [1, 6, 5],   # sides
    [2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7],
])
LEAN = 12.0


def box_frame(lean: float) -> np.ndarray:
    """8 corners of a 4 x 4 x 24 upright box (z up) whose top is moved +x by ``lean``."""
    x = np.array([-2, 2, 2, -2, -2, 2, 2, -2], dtype=np.float32)
    y = np.array([-2, -2, 2, 2, -2, -2, 2, 2], dtype=np.float32)
    z = np.array([-12, -12, -12, -12, 12, 12, 12, 12], dtype=np.float32)
    x[4:] += lean
    return np.stack([x, y, z], axis=1)


def leaning_box():
    """A 3-frame model: upright (stand01), leaning by LEAN (lean01), and upright again (death01).

    All vertices sample the left (green) half of :func:`two_colour_skin`.
    """
    frames = [("stand01", box_frame(0.0)), ("lean01", box_frame(LEAN)), ("death01", box_frame(0.0))]
    st = np.tile([[16, 16], [48, 16], [48, 48], [16, 48]], (2, 1))
    return build_model(frames, BOX_TRIANGLES, texcoords_px=st, skin_width=128, skin_height=64)


def two_colour_skin() -> np.ndarray:
    """A 128 x 64 skin: left half green (0, 200, 0), right half magenta-free blue (0, 0, 200)."""
    skin = np.zeros((64, 128, 4), dtype=np.uint8)
    skin[..., 3] = 255
    skin[:, :64, 1] = 200
    skin[:, 64:, 2] = 200
    return skin
