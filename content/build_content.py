"""Build Ballworld's content from scratch: the player and hoop MD2 models and their PCX skins.

Run ``python content/build_content.py`` (or ``python -m content.build_content``);
it rewrites content/models/ byte for byte the same every time. Nothing here
comes from a third party: the meshes are made of primitive parts posed per
frame, and the skins are painted with Pillow.

The player, "hopper", is a low-poly figure (head, torso, arms, legs) facing
+x in MD2's z-up space, with named frames stand01.., run1.., jump1..,
pain1.., death1.. so engines derive the animation ranges from the names.

The sprite sheets are flipbooks for ``kind = "image"`` sprites: a spinning
coin (8 cells of 32x32) and a walking beetle (4 cells).
"""
from __future__ import annotations

import math
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from popecs.md2 import build_model, save  # noqa: E402

OUT = Path(__file__).resolve().parent / "models"
SKIN = 128  # skin size in pixels

# skin regions (x0, y0, x1, y1) in pixels, one per body part
REGIONS = {
    "head": (0, 0, 64, 32),
    "torso": (64, 0, 128, 48),
    "arm": (0, 32, 64, 64),
    "leg": (0, 64, 64, 128),
    "shoe": (64, 64, 128, 96),
}


# --------------------------------------------------------------------------- meshes
def ellipsoid(center, radii, region, rings=6, segments=10):
    """Vertices, triangles and skin texcoords of a low-poly ellipsoid."""
    verts, st = [], []
    x0, y0, x1, y1 = REGIONS[region]
    for i in range(rings + 1):
        phi = math.pi * i / rings
        for j in range(segments + 1):
            theta = 2 * math.pi * j / segments
            verts.append((center[0] + radii[0] * math.sin(phi) * math.cos(theta),
                          center[1] + radii[1] * math.sin(phi) * math.sin(theta),
                          center[2] + radii[2] * math.cos(phi)))
            st.append((x0 + (x1 - x0 - 1) * j / segments, y0 + (y1 - y0 - 1) * i / rings))
    tris = []
    w = segments + 1
    for i in range(rings):
        for j in range(segments):
            a, b, c, d = i * w + j, i * w + j + 1, (i + 1) * w + j, (i + 1) * w + j + 1
            tris += [(a, b, c), (b, d, c)]
    return np.array(verts, np.float64), np.array(tris, np.int32), np.array(st, np.float64)


def box(lo, hi, region):
    """A box as 6 separately textured faces (24 vertices, 12 triangles), Quake winding."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    corners = np.array([[lo[0] if i & 1 == 0 else hi[0], lo[1] if i & 2 == 0 else hi[1],
                         lo[2] if i & 4 == 0 else hi[2]] for i in range(8)])
    faces = [(0, 2, 6, 4), (1, 5, 7, 3), (0, 4, 5, 1), (2, 3, 7, 6), (0, 1, 3, 2), (4, 6, 7, 5)]
    x0, y0, x1, y1 = REGIONS[region]
    verts, st, tris = [], [], []
    for f in faces:
        base = len(verts)
        for k, idx in enumerate(f):
            verts.append(corners[idx])
            st.append((x0 + (x1 - x0 - 1) * (k in (1, 2)), y0 + (y1 - y0 - 1) * (k in (2, 3))))
        tris += [(base, base + 1, base + 2), (base, base + 2, base + 3)]
    tris = np.array(tris, np.int32)
    # orient every face outward (cross(c - a, b - a) points out, as MD2 files wind)
    v = np.array(verts)
    centre = (lo + hi) / 2
    for t in range(len(tris)):
        a, b, c = v[tris[t]]
        if np.dot(np.cross(c - a, b - a), (a + b + c) / 3 - centre) < 0:
            tris[t] = tris[t][[0, 2, 1]]
    return v, tris, np.array(st, np.float64)


def fix_winding(verts, tris, centre):
    """Flip triangles so cross(c - a, b - a) points away from ``centre`` (a point, or one per triangle)."""
    out = tris.copy()
    a, b, c = verts[tris[:, 0]], verts[tris[:, 1]], verts[tris[:, 2]]
    n = np.cross(c - a, b - a)
    inward = np.einsum("ij,ij->i", n, (a + b + c) / 3 - centre) < 0
    out[inward] = out[inward][:, [0, 2, 1]]
    return out


class Part:
    """One rigid body part: rest-pose mesh, and the joint it turns around."""

    def __init__(self, name, verts, tris, st, joint):
        self.name, self.verts, self.tris, self.st, self.joint = name, verts, tris, st, np.asarray(joint, float)


def rot_y(angle):
    """Rotation about the model's y axis (the figure swings limbs in the x-z plane)."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def hopper_parts():
    """The figure's parts in rest pose, standing on z = 0, about 2 units tall, facing +x."""
    parts = []
    v, t, s = ellipsoid((0, 0, 1.72), (0.2, 0.2, 0.24), "head")
    parts.append(Part("head", v, fix_winding(v, t, np.array([0, 0, 1.72])), s, (0, 0, 1.45)))
    v, t, s = box((-0.16, -0.28, 0.95), (0.16, 0.28, 1.48), "torso")
    parts.append(Part("torso", v, t, s, (0, 0, 0.95)))
    for side in (-1, 1):
        v, t, s = box((-0.08, side * 0.3 - 0.08, 0.95), (0.08, side * 0.3 + 0.08, 1.45), "arm")
        parts.append(Part(f"arm{side}", v, t, s, (0, side * 0.3, 1.42)))
        v, t, s = box((-0.1, side * 0.13 - 0.1, 0.12), (0.1, side * 0.13 + 0.1, 0.96), "leg")
        parts.append(Part(f"leg{side}", v, t, s, (0, side * 0.13, 0.95)))
        v, t, s = box((-0.1, side * 0.13 - 0.1, 0.0), (0.22, side * 0.13 + 0.1, 0.12), "shoe")
        parts.append(Part(f"shoe{side}", v, t, s, (0, side * 0.13, 0.95)))
    return parts


def pose(parts, arm_l=0.0, arm_r=0.0, leg_l=0.0, leg_r=0.0, lean=0.0, lift=0.0, fall=0.0):
    """Vertex positions of all parts for one pose (angles in radians; ``fall`` tips the body backwards)."""
    out = []
    limb = {"arm-1": arm_l, "arm1": arm_r, "leg-1": leg_l, "leg1": leg_r, "shoe-1": leg_l, "shoe1": leg_r}
    for p in parts:
        v = p.verts
        angle = limb.get(p.name, 0.0)
        if angle:
            v = (v - p.joint) @ rot_y(angle).T + p.joint
        if (lean and p.name in ("head", "torso")) or (lean and p.name.startswith("arm")):
            hip = np.array([0, 0, 0.95])
            v = (v - hip) @ rot_y(lean).T + hip
        if fall:
            v = v @ rot_y(-fall).T
            v = v + np.array([0, 0, 0.25 * math.sin(fall)])
        out.append(v + np.array([0, 0, lift]))
    return np.concatenate(out)


def hopper_model():
    """The player model with stand, run, jump, pain and death animations."""
    parts = hopper_parts()
    tris, st, base = [], [], 0
    for p in parts:
        tris.append(p.tris + base)
        st.append(p.st)
        base += len(p.verts)
    tris, st = np.concatenate(tris), np.concatenate(st)
    frames = []
    for k in range(12):  # stand: breathing arm sway
        a = 0.08 * math.sin(2 * math.pi * k / 12)
        frames.append((f"stand{k + 1:02d}", pose(parts, arm_l=a, arm_r=-a, lift=0.01 * math.sin(2 * math.pi * k / 12))))
    for k in range(6):  # run: limbs swing in opposition
        s = math.sin(2 * math.pi * k / 6)
        frames.append((f"run{k + 1}", pose(parts, arm_l=0.9 * s, arm_r=-0.9 * s, leg_l=-0.8 * s, leg_r=0.8 * s,
                                           lean=0.15, lift=0.05 * abs(math.cos(2 * math.pi * k / 6)))))
    for k in range(6):  # jump: crouch, spring, tuck, reach
        f = k / 5
        frames.append((f"jump{k + 1}", pose(parts, arm_l=-2.4 * f, arm_r=-2.4 * f, leg_l=0.9 * math.sin(math.pi * f),
                                            leg_r=0.5 * math.sin(math.pi * f), lift=0.1 * math.sin(math.pi * f))))
    for k in range(4):  # pain: jolt backwards
        f = math.sin(math.pi * (k + 1) / 5)
        frames.append((f"pain{k + 1}", pose(parts, arm_l=-1.2 * f, arm_r=-1.0 * f, lean=-0.45 * f)))
    for k in range(8):  # death: topple backwards and lie still
        f = (k + 1) / 8
        frames.append((f"death{k + 1}", pose(parts, arm_l=-1.5 * f, arm_r=-1.3 * f, leg_l=0.3 * f,
                                             fall=(math.pi / 2) * f * f)))
    return build_model(frames, tris, st, skin_width=SKIN, skin_height=SKIN, skins=["hopper.pcx"])


def hoop_model():
    """The goal hoop: a ring on a post, standing in the x-z plane, slowly pulsing."""
    rings, tube = 24, 8
    frames = []
    for k in range(8):
        pulse = 1.0 + 0.04 * math.sin(2 * math.pi * k / 8)
        verts = []
        for i in range(rings):
            u = 2 * math.pi * i / rings
            for j in range(tube):
                w = 2 * math.pi * j / tube
                r = 1.0 * pulse + 0.12 * math.cos(w)
                verts.append((r * math.cos(u), 0.12 * math.sin(w), 1.6 + r * math.sin(u)))
        frames.append(np.array(verts))
    # vertices wrap around both circles; skin coordinates do not (a seam of their own, no squashed stripes)
    tris, tri_st = [], []
    for i in range(rings):
        for j in range(tube):
            a = i * tube + j
            b = ((i + 1) % rings) * tube + j
            c = i * tube + (j + 1) % tube
            d = ((i + 1) % rings) * tube + (j + 1) % tube
            sa, sb, sc, sd = (i * (tube + 1) + j, (i + 1) * (tube + 1) + j,
                              i * (tube + 1) + j + 1, (i + 1) * (tube + 1) + j + 1)
            tris += [(a, c, b), (b, c, d)]
            tri_st += [(sa, sc, sb), (sb, sc, sd)]
    st = [(4 + 120 * i / rings, 4 + 56 * j / tube) for i in range(rings + 1) for j in range(tube + 1)]
    # outward on a torus is away from the tube's own centre line (the ring of radius 1 around (0, 0, 1.6))
    tris, tri_st = np.array(tris, np.int32), np.array(tri_st, np.int32)
    v0 = frames[0]
    mid = (v0[tris[:, 0]] + v0[tris[:, 1]] + v0[tris[:, 2]]) / 3 - np.array([0, 0, 1.6])
    around = mid * np.array([1, 0, 1])
    tube_centre = around / np.linalg.norm(around, axis=1, keepdims=True) + np.array([0, 0, 1.6])
    ring_tris = fix_winding(v0, tris, tube_centre)
    flipped = (ring_tris != tris).any(axis=1)
    tri_st[flipped] = tri_st[flipped][:, [0, 2, 1]]
    # post under the ring
    pv, pt, ps = box((-0.08, -0.08, 0.0), (0.08, 0.08, 0.62), "torso")
    ps[:] = (64, 96)
    n = len(frames[0])
    all_frames = [(f"glow{k + 1}", np.concatenate([f, pv])) for k, f in enumerate(frames)]
    tris = np.concatenate([ring_tris, pt + n])
    tri_st = np.concatenate([tri_st, pt + len(st)])
    st = np.concatenate([np.array(st), ps])
    return build_model(all_frames, tris, st, tri_st, skin_width=SKIN, skin_height=SKIN, skins=["hoop.pcx"])


# --------------------------------------------------------------------------- skins
def hopper_skin() -> Image.Image:
    """The player's skin: face, shirt with a number, sleeves, jeans, red shoes."""
    img = Image.new("RGB", (SKIN, SKIN), (0, 0, 0))
    d = ImageDraw.Draw(img)
    d.rectangle(REGIONS["head"], fill=(236, 188, 150))
    d.rectangle((0, 0, 63, 8), fill=(92, 56, 30))  # hair on top
    d.rectangle((22, 0, 42, 22), fill=(92, 56, 30))  # hair at the back of the head (theta = pi mid-region)
    # the face is at the seam (theta = 0, facing +x): an eye either side of it, and the mouth
    d.ellipse((0, 12, 4, 16), fill=(30, 30, 60))
    d.ellipse((59, 12, 63, 16), fill=(30, 30, 60))
    d.line((0, 22, 5, 22), fill=(160, 60, 60), width=2)
    d.line((58, 22, 63, 22), fill=(160, 60, 60), width=2)
    d.rectangle(REGIONS["torso"], fill=(240, 140, 20))
    for y in range(4, 48, 10):
        d.line((64, y, 127, y), fill=(250, 200, 60), width=3)
    d.rectangle(REGIONS["arm"], fill=(230, 120, 20))
    d.rectangle(REGIONS["leg"], fill=(40, 70, 150))
    for x in range(0, 64, 8):
        d.line((x, 64, x, 127), fill=(50, 85, 170))
    d.rectangle(REGIONS["shoe"], fill=(200, 30, 30))
    d.rectangle((64, 96, 127, 127), fill=(120, 120, 130))
    return img


def hoop_skin() -> Image.Image:
    """The hoop's skin: bright stripes on the ring, grey post."""
    img = Image.new("RGB", (SKIN, SKIN), (255, 215, 0))
    d = ImageDraw.Draw(img)
    for x in range(4, 124, 20):
        d.rectangle((x, 0, x + 9, 63), fill=(230, 40, 160))
    d.rectangle((0, 64, 127, 127), fill=(150, 150, 160))
    return img


def save_pcx(img: Image.Image, path: Path) -> None:
    """An 8-bit paletted, RLE-compressed PCX, as Quake tools wrote skins."""
    img.convert("P", palette=Image.Palette.ADAPTIVE, colors=255, dither=Image.Dither.NONE).save(path, format="PCX")


# --------------------------------------------------------------------------- sprite sheets
SHEET_CELL = 32  # pixels per flipbook cell


def coin_sheet() -> Image.Image:
    """A spinning gold coin, 8 frames of 32x32 in a 4x2 grid: its face narrows to an edge and widens back.

    Frame k shows the coin turned by k/8 of a turn about its vertical axis: the face is |cos| wide
    (at least a 3-pixel edge), front frames gold with a star, back frames a darker gold.
    """
    cell = SHEET_CELL
    img = Image.new("RGBA", (4 * cell, 2 * cell), (0, 0, 0, 0))
    d = ImageDraw.Draw(img)
    for k in range(8):
        x0, y0 = (k % 4) * cell, (k // 4) * cell
        c = math.cos(2 * math.pi * k / 8)
        half = max(1.5, 13.0 * abs(c))
        cx, cy = x0 + cell / 2, y0 + cell / 2
        face = (250, 200, 40, 255) if c >= 0 else (200, 150, 30, 255)
        d.ellipse((cx - half, cy - 13, cx + half - 1, cy + 12), fill=face, outline=(150, 100, 10, 255))
        if c > 0.5:  # the star on the front face, squeezed with it
            pts = [(cx + 0.6 * half * math.sin(2 * math.pi * i / 10) * (1 if i % 2 == 0 else 0.45),
                    cy - 8 * math.cos(2 * math.pi * i / 10) * (1 if i % 2 == 0 else 0.45)) for i in range(10)]
            d.polygon(pts, fill=(255, 240, 150, 255))
    return img


def critter_sheet() -> Image.Image:
    """A beetle walking toward +x, 4 frames of 32x32 in a row: its legs swing in two alternating triples."""
    cell = SHEET_CELL
    img = Image.new("RGBA", (4 * cell, cell), (0, 0, 0, 0))
    d = ImageDraw.Draw(img)
    for k in range(4):
        x0 = k * cell
        swing = 4.0 * math.sin(2 * math.pi * k / 4)
        for i, lx in enumerate((9, 15, 21)):  # legs: the middle pair swings against the outer ones
            s = swing if i % 2 == 0 else -swing
            for side in (-1, 1):
                d.line((x0 + lx, 16, x0 + lx + s, 16 + side * 12), fill=(40, 30, 20, 255), width=2)
        d.ellipse((x0 + 6, 9, x0 + 24, 23), fill=(60, 160, 70, 255), outline=(20, 70, 30, 255))  # body
        d.line((x0 + 15, 9, x0 + 15, 23), fill=(20, 70, 30, 255))  # wing cases
        d.ellipse((x0 + 22, 12, x0 + 30, 20), fill=(30, 40, 35, 255))  # head, toward +x
        d.point([(x0 + 27, 14), (x0 + 27, 18)], fill=(255, 255, 255, 255))  # eyes
    return img


SHEET_MAKERS = {"coin_sheet.png": coin_sheet, "critter_sheet.png": critter_sheet}


def sprite_sheet_steps(out: Path) -> list[tuple[str, Callable[[], None]]]:
    """One build step per flipbook sprite sheet the sprite tests and the demo use (PNG, reproducible)."""
    def step(name: str, make: Callable[[], Image.Image]) -> tuple[str, Callable[[], None]]:
        return name, lambda: save_png(make(), out / name)
    return [step(name, make) for name, make in SHEET_MAKERS.items()]


def save_png(img: Image.Image, path: Path) -> None:
    """A PNG with no timestamp or other metadata, so the same picture gives the same bytes."""
    img.save(path, format="PNG", optimize=False, compress_level=9)


SHEETS = tuple(SHEET_MAKERS)
FILES = ("hopper.md2", "hopper.pcx", "hoop.md2", "hoop.pcx", *SHEETS)


# --------------------------------------------------------------------------- sound effects
SOUNDS_OUT = Path(__file__).resolve().parent / "sounds"


def build_sounds(out: Path = SOUNDS_OUT) -> list[Path]:
    """Write the sound effects (popecs.audio.synth.EFFECTS: hop, score, bump, ...) as ``out/NAME.wav``.

    16-bit mono WAV at 44100 Hz, synthesised from basic arithmetic only, so
    the bytes are the same on every machine.
    """
    from popecs.audio.synth import write_effects

    return write_effects(out)


def main(out: Path = OUT, progress: bool | None = None) -> None:
    """Write every content file into ``out`` (default: content/models), and the sound effects beside it.

    A progress bar shows on stderr while building, when it is a terminal
    (``progress`` True/False forces it on/off; ``--quiet`` turns it off).
    """
    from popecs.loop.progress import progress as bar

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    steps = (("hopper.md2", lambda: save(hopper_model(), out / "hopper.md2")),
             ("hopper.pcx", lambda: save_pcx(hopper_skin(), out / "hopper.pcx")),
             ("hoop.md2", lambda: save(hoop_model(), out / "hoop.md2")),
             ("hoop.pcx", lambda: save_pcx(hoop_skin(), out / "hoop.pcx")),
             *sprite_sheet_steps(out))
    with bar(total=len(steps), desc="building content", unit="file", enabled=progress) as building:
        for name, build in steps:
            building.set_postfix_str(name, refresh=False)
            build()
            building.update(1)
    for name in FILES:
        print(f"wrote {out / name} ({(out / name).stat().st_size:,} bytes)")
    for path in build_sounds(out.parent / "sounds"):  # the sound effects go beside the models folder
        print(f"wrote {path} ({path.stat().st_size:,} bytes)")


def cli(argv: list[str] | None = None) -> int:
    """The command line: ``[--out DIR] [--quiet]`` (``--help`` says so; nothing is built for a bad argument)."""
    import argparse

    p = argparse.ArgumentParser(prog="python -m content.build_content",
                                description="Rebuild Ballworld's MD2 models and PCX skins (and the sound effects, "
                                            "in the folder beside them), byte for byte the same.")
    p.add_argument("--out", type=Path, default=OUT, help=f"folder to write into (default: {OUT})")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    args = p.parse_args(argv)
    main(args.out, progress=False if args.quiet else None)
    return 0


if __name__ == "__main__":
    sys.exit(cli())
