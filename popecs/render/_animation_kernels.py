"""Compiled kernel for :class:`popecs.render.animation_system.MD2AnimationSystem`: one pass over the rows.

:func:`animate` does what the system's numpy form did with a dozen gathers
and masks over the MD2 rows (clocks, facing, the policy's state choice),
row by row with the same arithmetic, so the columns (and digests) are the
same to the last bit; the tests hold it to
:func:`popecs.render.animation_system.animate_reference`.
"""
from __future__ import annotations

import math

import numpy as np

from popecs.accel import kernel


@kernel
def animate(sprite_kind: np.ndarray, md2: int, anim_time: np.ndarray, speed: np.ndarray, dt: float, auto: bool,
            vel: np.ndarray, heading: np.ndarray, run_speed: float, layer: np.ndarray, death: np.ndarray,
            pain: np.ndarray, jump: np.ndarray, run: np.ndarray, stand: np.ndarray, dead: np.ndarray,
            hurt: np.ndarray, pos: np.ndarray, radius: np.ndarray, ymin: float, ground_gap: float,
            anim_state: np.ndarray) -> None:
    """Advance every MD2 row's clock and (if ``auto``) its facing and animation state, in place.

    A row is an MD2 row when ``sprite_kind == md2``. Its clock advances by
    ``dt * speed[row]`` (``dt`` where ``speed`` is empty). With ``auto``:
    it faces right (heading 0) when ``vx > run_speed`` and left (pi) when
    ``vx < -run_speed`` (only while ``dt > 0``); its new state is the first
    of death (``dead[row]``), pain (``hurt[row]``), jump (more than
    ``ground_gap`` above the floor ``ymin + radius``), run (``|vx| >
    run_speed``) that its model has (id >= 0 in the per-model tables, by
    ``layer[row]``), else stand; where that is a state (>= 0) and differs,
    the row takes it and its clock restarts at 0.
    """
    with_speed = speed.shape[0] > 0
    n_models = death.shape[0]
    for r in range(sprite_kind.shape[0]):
        if sprite_kind[r] != md2:
            continue
        if with_speed:
            anim_time[r] += dt * speed[r]
        else:
            anim_time[r] += dt
        if not auto:
            continue
        vx = vel[r, 0]
        if dt > 0:
            if vx > run_speed:
                heading[r] = 0.0
            if vx < -run_speed:
                heading[r] = math.pi
        m = int(layer[r])
        if m < 0:
            m += n_models
        if m < 0 or m >= n_models:
            raise IndexError("an MD2 row's sprite_layer is not a model index")
        if dead[r] and death[m] >= 0:
            new = death[m]
        elif hurt[r] and pain[m] >= 0:
            new = pain[m]
        elif pos[r, 1] - (ymin + radius[r]) > ground_gap and jump[m] >= 0:
            new = jump[m]
        elif abs(vx) > run_speed and run[m] >= 0:
            new = run[m]
        else:
            new = stand[m]
        if new >= 0 and anim_state[r] != new:
            anim_state[r] = new
            anim_time[r] = 0.0
