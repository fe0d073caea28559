"""The camera: Pop's viewer (zoom, track the player, scroller axis lock) over a 2D world."""
from popecs.camera.viewer import ANCHORS, FOV_MAX, FOV_MIN, FOV_START, TRACK_AXES, ZOOM_STEP, Camera, gl_bytes
from popecs.ecs.border import Border as Rect  # the world border is the camera's rectangle type too

__all__ = ["Camera", "ANCHORS", "Rect", "gl_bytes", "ZOOM_STEP", "FOV_MIN", "FOV_MAX", "FOV_START", "TRACK_AXES"]
