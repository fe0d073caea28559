"""Pop's viewer (cCritterViewer) as a plain camera over a 2D world.

The world is x-right, y-up, drawn on the z = 0 plane. The camera looks
straight down -z at its ``center``. At zoom 1 it shows ``show_fraction``
(Pop: 0.75) of the world's width and height, widened along one axis to the
viewport's aspect so nothing is stretched; ``zoom_by(f)`` shows 1/f as much.
Orthographic and perspective projections show the same rectangle of the
z = 0 plane: a perspective camera zooms by narrowing its field of view
(clamped to [pi/36, pi/2], start pi/6) from a fixed distance.

Tracking moves the view "just enough" to keep a target (the player plus a
look-ahead lead) inside the central ``track_fraction`` (0.85) of the view,
along the tracked axes only (an x-scroller tracks x only). The axis that does
not track rests where the ``anchor`` says (an x-scroller: the world's bottom
on the screen's bottom, so the ground stays in view). Then, on every axis,
the view is constrained so the *subject* (the player's body, not the lead
point) lies inside the same central band, the view is clamped to the world
border, and finally the subject is kept inside the view outright: the player
is on screen whatever the lead, zoom or window size. A subject that changes
identity (a restart) or jumps farther than half the view in one call (a
teleport, a wrap) makes the view snap to where a fresh start would put it.

Matrices are row-major numpy float32 (column vectors, ``clip = P @ V @ p``);
upload them with :func:`gl_bytes`.
"""
from __future__ import annotations

import math

import numpy as np

from popecs.ecs.border import Border as Rect  # the world border is the camera's rectangle type too

ZOOM_STEP = 1.1
FOV_MIN = math.pi / 36
FOV_MAX = math.pi / 2
FOV_START = math.pi / 6

#: Pop's world shapes and the axes their viewer tracks.
TRACK_AXES = {"rect": "xy", "xscroller": "x", "yscroller": "y"}

#: Where the axis that does not track rests: "ground" puts the world's low edge (bottom, or left in a
#: y-scroller) on the screen's edge, "center" the world's middle; "auto" is ground for an x-scroller's y axis
#: and center otherwise.
ANCHORS = ("auto", "ground", "center")


def gl_bytes(matrix: np.ndarray) -> bytes:
    """A row-major 4x4 matrix as the column-major float32 bytes a GLSL mat4 uniform wants."""
    return np.ascontiguousarray(np.asarray(matrix, dtype=np.float32).T).tobytes()


class Camera:
    """A 2D world viewer: zoom, orthographic/perspective, tracking, axis lock, border clamp.

    ``world`` is the world border (a Rect or (xmin, ymin, xmax, ymax));
    ``viewport`` the pixel size drawn into; ``track_axes`` is "xy", "x"
    (x-scroller) or "y" (y-scroller); ``clamp`` keeps the view inside the world
    (or centred on it along an axis where the view is the larger); ``anchor``
    (one of :data:`ANCHORS`) is where an axis that does not track rests.

    The subject given to :meth:`track` is remembered: zooming and resizing
    keep it in view too.
    """

    def __init__(self, world: Rect | tuple[float, float, float, float], viewport: tuple[int, int] = (1280, 720), *,
                 projection: str = "orthographic", zoom: float = 1.0, show_fraction: float = 0.75,
                 track_fraction: float = 0.85, track_axes: str = "xy", clamp: bool = True,
                 fov: float = FOV_START, zoom_limits: tuple[float, float] = (0.05, 200.0),
                 anchor: str = "auto") -> None:
        self.world = world if isinstance(world, Rect) else Rect(*map(float, world))
        if projection not in ("orthographic", "perspective"):
            raise ValueError(f"projection must be 'orthographic' or 'perspective', got {projection!r}")
        if track_axes not in ("xy", "x", "y", ""):
            raise ValueError(f"track_axes must be 'xy', 'x', 'y' or '', got {track_axes!r}")
        if anchor not in ANCHORS:
            raise ValueError(f"anchor must be one of {', '.join(ANCHORS)}, got {anchor!r}")
        self.projection = projection
        self.anchor = anchor
        self.show_fraction = float(show_fraction)
        self.track_fraction = float(track_fraction)
        self.track_axes = track_axes
        self.clamp = clamp
        self.zoom_limits = zoom_limits
        self.base_fov = float(min(max(fov, FOV_MIN), FOV_MAX))
        self.viewport = (int(viewport[0]), int(viewport[1]))
        self.center = np.array(self.world.center, dtype=np.float64)
        self._subject: tuple[np.ndarray, float] | None = None  # (position, radius) kept in view
        self._subject_key: object = None
        self._zoom = 1.0
        self.set_zoom(zoom)
        self._rest()

    # -- zoom and field of view ---------------------------------------------
    @property
    def zoom(self) -> float:
        """Current zoom factor: the view shows show_fraction/zoom of the world."""
        return self._zoom

    def set_zoom(self, zoom: float) -> None:
        """Set the zoom, clamped to the zoom limits (and, in perspective, to the fov range)."""
        lo, hi = self.zoom_limits
        zoom = min(max(float(zoom), lo), hi)
        if self.projection == "perspective":
            t0 = math.tan(self.base_fov / 2)
            zoom = min(max(zoom, t0 / math.tan(FOV_MAX / 2)), t0 / math.tan(FOV_MIN / 2))
        self._zoom = zoom
        self._settle()

    def zoom_by(self, factor: float) -> None:
        """Multiply the zoom by ``factor`` (>1 shows less of the world, closer)."""
        self.set_zoom(self._zoom * factor)

    def zoom_in(self) -> None:
        """Pop's Insert key: zoom by 1.1."""
        self.zoom_by(ZOOM_STEP)

    def zoom_out(self) -> None:
        """Pop's Delete key: zoom by 1/1.1."""
        self.zoom_by(1.0 / ZOOM_STEP)

    @property
    def fov(self) -> float:
        """Vertical field of view in radians of the perspective projection, in [pi/36, pi/2]."""
        return 2.0 * math.atan(math.tan(self.base_fov / 2) / self._zoom)

    # -- the visible rectangle ----------------------------------------------
    def resize(self, width: int, height: int) -> None:
        """A new viewport size: the view widens or narrows to keep the aspect, never stretches."""
        self.viewport = (max(1, int(width)), max(1, int(height)))
        self._settle()

    @property
    def aspect(self) -> float:
        """Viewport width / height."""
        return self.viewport[0] / self.viewport[1]

    def half_extents(self) -> tuple[float, float]:
        """Half width and half height of the visible world rectangle."""
        w = self.world.width * self.show_fraction / self._zoom
        h = self.world.height * self.show_fraction / self._zoom
        if w / h < self.aspect:
            w = h * self.aspect
        else:
            h = w / self.aspect
        return 0.5 * w, 0.5 * h

    def view_rect(self) -> Rect:
        """The rectangle of the z = 0 plane currently on screen."""
        hw, hh = self.half_extents()
        cx, cy = self.center
        return Rect(cx - hw, cy - hh, cx + hw, cy + hh)

    def look_at(self, x: float, y: float) -> None:
        """Centre the view on (x, y) (then clamped to the world, and the tracked subject kept in view)."""
        self.center[:] = (x, y)
        self._settle()

    @property
    def subject(self) -> tuple[np.ndarray, float] | None:
        """The (position, radius) the view keeps inside it, from the last :meth:`track`; None before one."""
        return self._subject

    def contains(self, position: tuple[float, float] | np.ndarray, radius: float = 0.0) -> bool:
        """Whether the disc's bounding square (``position`` +- ``radius``) lies wholly in the view."""
        r = self.view_rect()
        x, y = float(position[0]), float(position[1])
        eps = 1e-9 * max(r.width, r.height)
        return (r.xmin - eps <= x - radius and x + radius <= r.xmax + eps
                and r.ymin - eps <= y - radius and y + radius <= r.ymax + eps)

    # -- constraints ---------------------------------------------------------
    def _rest(self) -> None:
        """Put each axis that does not track where the anchor says (clamping then settles it)."""
        hw, hh = self.half_extents()
        w = self.world
        for axis, half, lo, hi in ((0, hw, w.xmin, w.xmax), (1, hh, w.ymin, w.ymax)):
            if "xy"[axis] in self.track_axes:
                continue
            ground = self.anchor == "ground" or (self.anchor == "auto" and axis == 1 and self.track_axes == "x")
            if ground and 2 * half < hi - lo:
                self.center[axis] = lo + half
            else:
                self.center[axis] = 0.5 * (lo + hi)

    def _keep(self, fraction: float) -> None:
        """Move the view the least so the subject's body lies in the central ``fraction`` of it, on both axes.

        A body too big for that part of the view is centred.
        """
        if self._subject is None:
            return
        pos, radius = self._subject
        for axis, half in zip((0, 1), self.half_extents(), strict=True):
            band = half * fraction
            lo, hi = pos[axis] + radius - band, pos[axis] - radius + band  # the centres that keep it in the band
            if lo > hi:
                self.center[axis] = pos[axis]
            else:
                self.center[axis] = min(max(self.center[axis], lo), hi)

    def _clamp(self) -> None:
        if not self.clamp:
            return
        hw, hh = self.half_extents()
        w = self.world
        for axis, half, lo, hi in ((0, hw, w.xmin, w.xmax), (1, hh, w.ymin, w.ymax)):
            if 2 * half >= hi - lo:
                self.center[axis] = 0.5 * (lo + hi)
            else:
                self.center[axis] = min(max(self.center[axis], lo + half), hi - half)

    def _settle(self) -> None:
        """Subject into the tracking band, view into the world, then the subject into the view, come what may.

        The last step only moves the view when clamping pushed the subject out,
        which happens only to a body that pokes out of the world (a wrapping
        one straddling the border).
        """
        self._keep(self.track_fraction)
        self._clamp()
        self._keep(1.0)

    # -- tracking ------------------------------------------------------------
    def track(self, target: tuple[float, float] | np.ndarray, subject: tuple[float, float] | np.ndarray | None = None,
              radius: float = 0.0, *, key: object = None, snap: bool = False) -> None:
        """Follow ``target`` (the player plus any lead) while keeping ``subject`` (the player) in view.

        The tracked axes move just enough that ``target`` lies in the central
        ``track_fraction`` of the view (an x-scroller never bobs vertically
        when the player hops); the others rest where the anchor says. Then
        the subject (default: the target) with ``radius`` is kept inside that
        central part on every axis (a lead too long for the view shrinks),
        and inside the view whatever the clamp. The view snaps, centring the
        target as a fresh start would, when ``snap`` is set, when ``key`` (the
        subject's identity) differs from the last call's, or when the subject
        moved more than half the view since the last call (a teleport).
        """
        target = np.asarray(target, dtype=np.float64)[:2]
        subject = target.copy() if subject is None else np.asarray(subject, dtype=np.float64)[:2].copy()
        hw, hh = self.half_extents()
        if self._subject is not None:
            moved = np.abs(subject - self._subject[0])
            snap = snap or key != self._subject_key or bool(moved[0] > hw or moved[1] > hh)
        for axis, half in ((0, hw), (1, hh)):
            if "xy"[axis] not in self.track_axes:
                continue
            if snap:
                self.center[axis] = target[axis]
                continue
            margin = half * self.track_fraction
            offset = float(target[axis]) - self.center[axis]
            if offset > margin:
                self.center[axis] += offset - margin
            elif offset < -margin:
                self.center[axis] += offset + margin
        self._rest()
        self._subject = (subject, max(0.0, float(radius)))
        self._subject_key = key
        self._settle()

    # -- mapping -------------------------------------------------------------
    def world_to_screen(self, points: np.ndarray | tuple[float, float]) -> np.ndarray:
        """World (x, y) points on z = 0 to pixel coordinates (x right, y down from the top row).

        Accepts (2,) or (N, 2); returns float64 of the same shape. Pixel (0, 0)
        is the top-left corner of the top-left pixel, matching read_pixels().
        """
        p = np.asarray(points, dtype=np.float64)
        r = self.view_rect()
        w, h = self.viewport
        sx = (p[..., 0] - r.xmin) / r.width * w
        sy = (r.ymax - p[..., 1]) / r.height * h
        return np.stack([sx, sy], axis=-1)

    def screen_to_world(self, pixels: np.ndarray | tuple[float, float]) -> np.ndarray:
        """Pixel coordinates (y down) back to world (x, y) on the z = 0 plane."""
        s = np.asarray(pixels, dtype=np.float64)
        r = self.view_rect()
        w, h = self.viewport
        x = r.xmin + s[..., 0] / w * r.width
        y = r.ymax - s[..., 1] / h * r.height
        return np.stack([x, y], axis=-1)

    # -- matrices for shaders -----------------------------------------------
    def distance(self) -> float:
        """Height of the perspective eye above the z = 0 plane.

        The eye stays where zoom 1 would put it; zooming narrows the fov, so
        the z = 0 plane shows exactly view_rect() in both projections.
        """
        _, hh = self.half_extents()
        return hh * self._zoom / math.tan(self.base_fov / 2)

    def view_matrix(self) -> np.ndarray:
        """World to eye space: translate the view centre to the origin (and back by the eye height)."""
        m = np.eye(4, dtype=np.float32)
        m[0, 3] = -self.center[0]
        m[1, 3] = -self.center[1]
        if self.projection == "perspective":
            m[2, 3] = -self.distance()
        return m

    def projection_matrix(self) -> np.ndarray:
        """Eye to clip space, orthographic or perspective, showing view_rect() at z = 0."""
        hw, hh = self.half_extents()
        if self.projection == "orthographic":
            depth = 10.0 * max(self.world.width, self.world.height)
            m = np.eye(4, dtype=np.float32)
            m[0, 0] = 1.0 / hw
            m[1, 1] = 1.0 / hh
            m[2, 2] = -1.0 / depth  # eye z in [-depth, depth] -> ndc [1, -1]: nearer (higher z) is smaller depth
            return m
        d = self.distance()
        near, far = d * 0.05, d * 20.0
        f = 1.0 / math.tan(self.fov / 2)
        m = np.zeros((4, 4), dtype=np.float32)
        m[0, 0] = f / self.aspect
        m[1, 1] = f
        m[2, 2] = (far + near) / (near - far)
        m[2, 3] = 2 * far * near / (near - far)
        m[3, 2] = -1.0
        return m

    def view_projection(self) -> np.ndarray:
        """projection_matrix() @ view_matrix(): world to clip space, row-major float32."""
        matrix: np.ndarray = (self.projection_matrix() @ self.view_matrix()).astype(np.float32)
        return matrix

    def pixel_size(self) -> float:
        """World units per pixel at z = 0 (for antialiasing widths, HUD placement)."""
        return self.view_rect().width / self.viewport[0]
