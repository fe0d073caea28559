"""Piles that rest: stacks and piles held on floors, a gas's energy kept, the two-body laws kept, the kernel checked.

The scenes are the benchmark's (``benchmarks/bench_piles.py``); ``SOLVER``
names the response they run with (``"jacobi"``: the previous one, on which
the stack, pile, gas and squeeze tests fail). The kernel is checked against
:func:`reference_solve`, a plain-Python transcription of the same algorithm.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from benchmarks import bench_piles as piles
from popecs.collisions import brute_force_pairs, circle_contacts
from popecs.collisions._response_kernels import SHOCK_PASSES, SHOCK_SLOPE, TOLERANCE
from popecs.collisions.narrowphase import Contacts
from popecs.collisions.response import EDGE_BOUNCE, Edges, Planes, resolve, resolve_jacobi, solve
from popecs.ecs import BodySpec
from popecs.physics import Border, Gravity

SOLVER = "iterated"


def _legacy() -> bool:
    return SOLVER == "jacobi"


# -- scenes under gravity ---------------------------------------------------------------------------------
def test_a_stack_of_ten_rests_on_the_border_floor():
    sim = piles.stack_scene(legacy=_legacy())
    assert piles.run_for_overlap(sim) <= 0.05
    cols = sim.world.columns
    assert np.abs(cols.vel).max() < 0.2, "a resting stack does not jitter"
    sim.world.close()


def test_a_stack_of_ten_rests_on_a_wall_floor():
    sim = piles.stack_scene(wall=True, legacy=_legacy())
    assert piles.run_for_overlap(sim) <= 0.05
    assert sim.world.columns.pos[:, 1].min() >= 1.5 - 1e-6, "the bottom ball is held on the wall's top face"
    sim.world.close()


@pytest.mark.parametrize("wall", [False, True], ids=["border-floor", "wall-floor"])
def test_a_pile_of_sixty_rests(wall):
    sim = piles.pile_scene(wall=wall, legacy=_legacy())
    assert piles.run_for_overlap(sim) <= 0.05
    floor = 1.0 if wall else 0.0
    cols = sim.world.columns
    assert (cols.pos[:, 1] - cols.radius).min() >= floor - 1e-6, "nothing is pushed through the floor"
    sim.world.close()


def test_a_resting_stack_does_not_creep():
    sim = piles.stack_scene(legacy=_legacy())
    sim.step(600)
    before = sim.world.columns.pos.copy()
    sim.step(240)
    assert np.abs(sim.world.columns.pos - before).max() < 1e-3
    sim.world.close()


def test_an_elastic_gas_keeps_its_kinetic_energy():
    sim = piles.gas_scene(legacy=_legacy())
    assert piles.run_for_drift(sim) <= 0.01
    sim.world.close()


# -- the two-body laws ---------------------------------------------------------------------------------------
def _pair(x1=0.9, v0=(1.0, 0.0), v1=(-1.0, 0.0), m=(1.0, 1.0), b=(1.0, 1.0), fixed=(False, False), y1=0.0):
    pos = np.array([[0.0, 0.0], [x1, y1]])
    vel = np.array([v0, v1], dtype=float)
    return pos, vel, np.array(m, dtype=float), np.array(b, dtype=float), np.array(fixed)


def _contact(pos, radius=(0.5, 0.5)):
    r = np.array(radius)
    c = circle_contacts(pos, r, np.array([0]), np.array([1]))
    assert len(c) == 1 and c.depth[0] > 0
    return c


def test_an_isolated_pair_conserves_momentum_and_energy_at_bounciness_one():
    worst_p, worst_e = piles.isolated_pairs(500, respond=resolve)
    assert worst_p < 1e-12 and worst_e < 1e-12


def test_unequal_masses_exchange_as_pop_says():
    pos, vel, m, b, fixed = _pair(v0=(2.0, 0.0), v1=(0.0, 0.0), m=(1.0, 3.0))
    resolve(pos, vel, m, b, fixed, _contact(pos))
    # 1D elastic impact: v0' = (m0 - m1) / (m0 + m1) * 2 = -1, v1' = 2 m0 / (m0 + m1) * 2 = 1
    np.testing.assert_allclose(vel, [[-1.0, 0.0], [1.0, 0.0]], atol=1e-12)
    assert pos[1, 0] - pos[0, 0] == pytest.approx(1.0)


def test_a_fixed_body_reflects_the_other_and_is_not_moved():
    pos, vel, m, b, fixed = _pair(v0=(1.5, 0.5), v1=(0.0, 0.0), fixed=(False, True), b=(0.8, 1.0))
    resolve(pos, vel, m, b, fixed, _contact(pos))
    np.testing.assert_allclose(vel[0], [-1.5 * 0.8, 0.5], atol=1e-12)  # normal reversed times e, tangent kept
    np.testing.assert_array_equal(vel[1], [0.0, 0.0])
    np.testing.assert_array_equal(pos[1], [0.9, 0.0])


def test_separating_pairs_and_sensors_get_nothing():
    pos, vel, m, b, fixed = _pair(v0=(-1.0, 0.0), v1=(1.0, 0.0))
    c = _contact(pos)
    resolve(pos, vel, m, b, fixed, c)
    np.testing.assert_array_equal(vel, [[-1.0, 0.0], [1.0, 0.0]])
    pos, vel, m, b, fixed = _pair()
    before = pos.copy(), vel.copy()
    solve(pos, vel, m, b, fixed, _contact(pos), solid=np.array([True, False]))
    np.testing.assert_array_equal(pos, before[0])
    np.testing.assert_array_equal(vel, before[1])


# -- many bodies at once --------------------------------------------------------------------------------------
def test_a_ball_squeezed_between_two_others_gets_pushes_that_do_not_cancel():
    pos = np.array([[-0.8, 0.0], [0.0, 0.0], [0.8, 0.0]])
    vel = np.zeros((3, 2))
    radius = np.full(3, 0.5)
    c = circle_contacts(pos, radius, *brute_force_pairs(pos, radius))
    respond = resolve_jacobi if _legacy() else resolve
    respond(pos, vel, np.ones(3), np.ones(3), np.zeros(3, bool), c.select(c.depth > 0))
    gaps = np.diff(pos[:, 0]) - 1.0
    assert gaps.min() > -0.01 * 0.2, f"overlaps left: {-gaps}"  # of 0.2 each (the old response left half)
    assert pos[0, 0] < -0.8 and pos[2, 0] > 0.8 and abs(pos[1, 0]) < 0.01


def test_same_input_same_output_bit_for_bit():
    def run():
        sim = piles.pile_scene(count=30)
        sim.step(240)
        out = sim.world.columns.pos.copy(), sim.world.columns.vel.copy()
        sim.world.close()
        return out

    (p1, v1), (p2, v2) = run(), run()
    assert p1.tobytes() == p2.tobytes() and v1.tobytes() == v2.tobytes()


def test_walls_still_report_the_balls_the_solve_holds_on_them(make_sim):
    sim = make_sim(border=Border.sized(10, 20, (-5, -10)))
    sim.world.add_force("gravity", Gravity(9.8))
    floor = sim.collisions.add_wall(-5, -1, 5, 0, bounciness=0.0)
    for k in range(4):
        sim.world.spawn(body=BodySpec(position=(0.0, 0.5 + k), radius=0.5, bounciness=0.0, forces=("gravity",),
                                      max_speed=50))
    sim.step(240)
    hits = sim.collisions.walls.last_hits
    assert floor in hits.wall.tolist()
    assert sim.world.columns.pos[:, 1].min() == pytest.approx(0.5, abs=1e-3)


def test_iteration_options_are_checked(make_sim):
    with pytest.raises(ValueError, match="velocity_iterations"):
        make_sim(velocity_iterations=0)
    with pytest.raises(ValueError, match="position_iterations"):
        make_sim(position_iterations=2.5)
    with pytest.raises(ValueError, match="rest_steps"):
        make_sim(rest_steps=-1)
    with pytest.raises(ValueError, match="contact_margin"):
        make_sim(contact_margin=math.inf)
    with pytest.raises(ValueError, match="solver"):
        make_sim(solver="magic")


# -- the kernel against a plain-Python transcription -------------------------------------------------------------
def reference_solve(pos, vel, mass, bounce, fixed, absorber, solid, acc, contacts, planes, border, edge_x, edge_y,
                    radius, margin, dt, rest_steps, separation, velocity_iterations, position_iterations):
    """The iterated response, one float at a time: constraints, targets, islands, passes, shock sweeps.

    Returns (physical, held) as :func:`popecs.collisions.response.solve` does.
    """
    n = len(pos)
    w = [0.0 if (fixed[r] or absorber[r]) else 1.0 / mass[r] for r in range(n)]
    g = [(acc[r, 0], acc[r, 1]) if len(acc) else (0.0, 0.0) for r in range(n)]
    p = [[float(pos[r, 0]), float(pos[r, 1])] for r in range(n)]
    v = [[float(vel[r, 0]), float(vel[r, 1])] for r in range(n)]
    cons = []  # dicts: a, b (-1 obstacle), nx, ny, depth0, e, wall (-1 none)
    physical = 0
    for k in range(len(contacts)):
        i, j = int(contacts.i[k]), int(contacts.j[k])
        if not (solid[i] and solid[j]):
            continue
        physical += contacts.depth[k] > 0
        if contacts.depth[k] > -margin and (w[i] > 0 or w[j] > 0):
            cons.append(dict(a=i, b=j, nx=contacts.normal[k, 0], ny=contacts.normal[k, 1], depth0=contacts.depth[k],
                             e=bounce[i] * bounce[j], wall=-1))
    in_contact = {c["a"] for c in cons if w[c["a"]] > 0} | {c["b"] for c in cons if w[c["b"]] > 0}
    for k in range(len(planes)):
        r = int(planes.row[k])
        cons.append(dict(a=r, b=-1, nx=planes.normal[k, 0], ny=planes.normal[k, 1], depth0=planes.depth[k],
                         e=planes.bounciness[k] * bounce[r], wall=k))
        in_contact.add(r)
    bounds = (border.xmin, border.xmax, border.ymin, border.ymax)
    for r in sorted(in_contact):
        if w[r] == 0:
            continue
        for axis in range(2):
            code = (edge_x if axis == 0 else edge_y)[r]
            if not math.isfinite(EDGE_BOUNCE[code]):
                continue
            lo, hi = bounds[2 * axis] + radius[r], bounds[2 * axis + 1] - radius[r]
            if lo > hi:
                continue
            for high, near, depth in ((0, p[r][axis] - lo < radius[r], lo - p[r][axis]),
                                      (1, hi - p[r][axis] < radius[r], p[r][axis] - hi)):
                if near:
                    normal = [0.0, 0.0]
                    normal[axis] = 1.0 if high else -1.0
                    cons.append(dict(a=r, b=-1, nx=normal[0], ny=normal[1], depth0=depth,
                                     e=EDGE_BOUNCE[code] * bounce[r], wall=-1))
    # targets
    vscale = pscale = 0.0
    for c in cons:
        a, b = c["a"], c["b"]
        c["wa"], c["wb"] = w[a], (w[b] if b >= 0 else 0.0)
        a_mag = math.sqrt(g[a][0] * g[a][0] + g[a][1] * g[a][1])
        if b >= 0:
            u0 = (v[a][0] - v[b][0]) * c["nx"] + (v[a][1] - v[b][1]) * c["ny"]
            c["start"] = (p[b][0] - p[a][0]) * c["nx"] + (p[b][1] - p[a][1]) * c["ny"]
            a_mag = max(a_mag, math.sqrt(g[b][0] * g[b][0] + g[b][1] * g[b][1]))
        else:
            u0 = v[a][0] * c["nx"] + v[a][1] * c["ny"]
            c["start"] = -(p[a][0] * c["nx"] + p[a][1] * c["ny"])
        rest = rest_steps * dt * a_mag
        d0 = c["depth0"]
        c["resid"] = 0.0
        if d0 > 0:
            c["target"] = -c["e"] * u0 if u0 > rest else 0.0
            c["resid"] = (1.0 - separation) * d0
        elif rest == 0:
            c["target"] = math.inf
        elif b < 0:
            c["target"] = max(u0, 0.0)
        else:
            gap_speed = -d0 / dt if dt > 0 else 0.0
            c["target"] = -c["e"] * u0 if u0 > max(rest, gap_speed) else gap_speed
        c["lam"] = 0.0
        vscale = max(vscale, abs(u0), rest)
        pscale = max(pscale, abs(d0))
    vtol, ptol = TOLERANCE * vscale, TOLERANCE * pscale
    # islands: bodies linked by constraints between two movable bodies
    root = list(range(n))

    def find(q):
        while root[q] != q:
            q = root[q]
        return q

    for c in cons:
        if c["b"] >= 0 and c["wa"] > 0 and c["wb"] > 0:
            ra, rb = find(c["a"]), find(c["b"])
            root[max(ra, rb)] = min(ra, rb)
    islands: dict[int, list[dict]] = {}
    for c in cons:
        islands.setdefault(find(c["a"] if (c["wa"] > 0 or c["b"] < 0) else c["b"]), []).append(c)

    def impulse(c, wa, wb):
        wsum = wa + wb
        if wsum == 0:
            return 0.0
        a, b = c["a"], c["b"]
        if b >= 0:
            u = (v[a][0] - v[b][0]) * c["nx"] + (v[a][1] - v[b][1]) * c["ny"]
        else:
            u = v[a][0] * c["nx"] + v[a][1] * c["ny"]
        new = max(c["lam"] + (u - c["target"]) * (1.0 / wsum), 0.0)  # the kernel multiplies by 1 / w
        d = new - c["lam"]
        if d != 0:
            v[a][0] -= d * wa * c["nx"]
            v[a][1] -= d * wa * c["ny"]
            if b >= 0:
                v[b][0] += d * wb * c["nx"]
                v[b][1] += d * wb * c["ny"]
        c["lam"] = new
        return abs(d) * wsum

    def push(c, wa, wb):
        wsum = wa + wb
        if wsum == 0:
            return 0.0
        a, b = c["a"], c["b"]
        if b >= 0:
            now = (p[b][0] - p[a][0]) * c["nx"] + (p[b][1] - p[a][1]) * c["ny"]
        else:
            now = -(p[a][0] * c["nx"] + p[a][1] * c["ny"])
        over = c["depth0"] - (now - c["start"])
        amount = over - c["resid"]
        if amount <= 0:
            return 0.0
        p[a][0] -= amount * (wa / wsum) * c["nx"]
        p[a][1] -= amount * (wa / wsum) * c["ny"]
        if b >= 0:
            p[b][0] += amount * (wb / wsum) * c["nx"]
            p[b][1] += amount * (wb / wsum) * c["ny"]
        if c["wall"] >= 0:
            held[c["wall"]] = max(held[c["wall"]], over)
        return amount

    def passes(group, iterations, alternate, step, tol, masses):
        for it in range(iterations if len(group) > 1 else len(group)):
            seq = group[::-1] if alternate and it % 2 == 1 and len(group) > 2 else group
            seq = seq[1:] if alternate and it > 0 and len(group) > 2 else seq  # the turn: not revisited
            if max((step(c, *masses(c)) for c in seq), default=0.0) <= tol:
                break

    def shock_groups():
        groups = []
        for members in islands.values():
            if len(members) < 2 or not len(acc):
                continue
            movers = []
            for order, c in enumerate(members):
                a, b = c["a"], c["b"]
                if c["target"] < 0 or c["wa"] + c["wb"] == 0:
                    continue
                gx, gy = g[a]
                if b >= 0:
                    gx, gy = gx + g[b][0], gy + g[b][1]
                gm = math.sqrt(gx * gx + gy * gy)
                if gm == 0:
                    continue
                down = (gx * c["nx"] + gy * c["ny"]) / gm
                c["sa"], c["sb"] = c["wa"], c["wb"]
                if b < 0 or c["wb"] == 0:
                    mover = a
                elif c["wa"] == 0:
                    mover = b
                elif down > SHOCK_SLOPE:
                    c["sb"], mover = 0.0, a
                elif down < -SHOCK_SLOPE:
                    c["sa"], mover = 0.0, b
                else:
                    continue
                height = -(gx * p[mover][0] + gy * p[mover][1]) / gm
                movers.append((height, mover, order, c))
            movers.sort(key=lambda t: t[:3])
            for _, mover, _, c in movers:
                if groups and groups[-1][0] == mover and groups[-1][2] is members:
                    groups[-1][1].append(c)
                else:
                    groups.append((mover, [c], members))
        return [cs for _, cs, _ in groups]

    held = [-1.0] * len(planes)
    normal_masses = lambda c: (c["wa"], c["wb"])  # noqa: E731
    shock_masses = lambda c: (c["sa"], c["sb"])  # noqa: E731
    for members in islands.values():
        passes(members, velocity_iterations, True, impulse, vtol, normal_masses)
    shocks = shock_groups()
    for group in shocks:
        passes(group, SHOCK_PASSES, False, impulse, vtol, shock_masses)
    for members in islands.values():
        passes(members, position_iterations, True, push, ptol, normal_masses)
    for group in shocks:
        passes(group, SHOCK_PASSES, False, push, ptol, shock_masses)
    for c in cons:
        if c["wall"] >= 0 and c["lam"] > 0 and held[c["wall"]] < 0:
            held[c["wall"]] = 0.0
    for r in range(n):
        if w[r] > 0:
            pos[r] = p[r]
            vel[r] = v[r]
    return physical, np.array(held)


def _random_scene(seed: int):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(3, 40))
    border = Border.sized(8.0, 6.0, (0.0, 0.0))
    radius = rng.uniform(0.3, 0.7, n)
    pos = np.column_stack([rng.uniform(0.2, 7.8, n), rng.uniform(0.2, 5.8, n)])
    pos[: n // 3, 1] = radius[: n // 3] + rng.uniform(0, 0.02, n // 3)  # some resting near the floor
    vel = rng.normal(0, 2, (n, 2))
    mass = rng.uniform(0.2, 3.0, n)
    bounce = rng.uniform(0.0, 1.0, n)
    fixed = rng.uniform(size=n) < 0.1
    absorber = rng.uniform(size=n) < 0.05
    solid = rng.uniform(size=n) < 0.9
    acc = np.zeros((n, 2)) if seed % 3 == 0 else np.tile([0.0, -9.8], (n, 1))
    edge_x = rng.choice(np.array([0, 1, 2, 3], dtype=np.int8), n)
    edge_y = np.zeros(n, dtype=np.int8)
    i, j = brute_force_pairs(pos, radius)
    contacts = circle_contacts(pos, radius, i, j, skin=0.05)
    floor = contacts.i[: min(3, len(contacts))]
    planes = Planes(floor.astype(np.intp), np.tile([0.0, -1.0], (len(floor), 1)),
                    (radius[floor] + 0.01 - pos[floor, 1]), np.full(len(floor), 0.5))
    return dict(pos=pos, vel=vel, mass=mass, bounce=bounce, fixed=fixed, absorber=absorber, solid=solid, acc=acc,
                contacts=contacts, planes=planes, border=border, edge_x=edge_x, edge_y=edge_y, radius=radius)


@pytest.mark.parametrize("seed", range(12))
def test_the_kernel_matches_the_plain_python_reference(seed):
    s = _random_scene(seed)
    options = dict(margin=0.05, dt=1 / 120, rest_steps=2.0, separation=0.9 if seed % 4 == 1 else 1.0,
                   velocity_iterations=6, position_iterations=5)
    pos, vel = s["pos"].copy(), s["vel"].copy()
    got_physical, got_held = solve(pos, vel, s["mass"], s["bounce"], s["fixed"] | s["absorber"], s["contacts"],
                                   solid=s["solid"], radius=s["radius"], acc=s["acc"],
                                   force_acc=np.zeros_like(s["acc"]),
                                   planes=s["planes"], edges=Edges(s["border"], s["edge_x"], s["edge_y"]),
                                   margin=options["margin"], dt=options["dt"], separation=options["separation"],
                                   velocity_iterations=options["velocity_iterations"],
                                   position_iterations=options["position_iterations"], rest_steps=options["rest_steps"])
    ref_pos, ref_vel = s["pos"].copy(), s["vel"].copy()
    ref_physical, ref_held = reference_solve(ref_pos, ref_vel, s["mass"], s["bounce"], s["fixed"], s["absorber"],
                                             s["solid"], s["acc"], s["contacts"], s["planes"], s["border"],
                                             s["edge_x"], s["edge_y"], s["radius"], **options)
    assert got_physical == ref_physical
    np.testing.assert_allclose(vel, ref_vel, rtol=0, atol=1e-12)
    np.testing.assert_allclose(pos, ref_pos, rtol=0, atol=1e-12)
    np.testing.assert_allclose(got_held, ref_held, rtol=0, atol=1e-12)
    assert not np.array_equal(pos, s["pos"]) or len(s["contacts"]) == 0


def test_no_contacts_change_nothing():
    pos, vel = np.zeros((2, 2)), np.ones((2, 2))
    physical, held = solve(pos, vel, np.ones(2), np.ones(2), np.zeros(2, bool), Contacts.empty())
    assert physical == 0 and len(held) == 0
    np.testing.assert_array_equal(vel, 1.0)
