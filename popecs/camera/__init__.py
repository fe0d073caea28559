"""The camera: Pop's viewer (zoom, track the player, scroller axis lock) over a 2D world."""
from popecs.camera.viewer import ANCHORS, FOV_MAX, FOV_MIN, FOV_START, TRACK_AXES, ZOOM_STEP, Camera, Rect, gl_bytes

__all__ = ["Camera", "ANCHORS", "Rect", "gl_bytes", "ZOOM_STEP", "FOV_MIN", "FOV_MAX", "FOV_START", "TRACK_AXES"]
