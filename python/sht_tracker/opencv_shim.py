"""TrackerSHT: the SHT tracker behind cv2's tracker interface, so that a loop written for
cv2.TrackerCSRT_create() runs with one changed line:

    tracker = sht_tracker.TrackerSHT.create()   # was cv2.TrackerCSRT_create()
    tracker.init(frame, bbox)                   # bbox (x, y, w, h), 0-based, as cv2's
    ok, bbox = tracker.update(frame)
"""
from ._tracker import Tracker


class TrackerSHT:
    """cv2.Tracker-style SHT. update() gives (ok, (x, y, w, h)) with whole-pixel values as cv2's
    Rect; ok is False when the frame is rejected or the target is lost (status lost or
    no_target). The full result of the last call, float box included, is in last_result."""

    def __init__(self, params=None):
        self._tracker = Tracker(params)
        self._bbox = (0, 0, 0, 0)
        self.last_result = None

    @staticmethod
    def create(params=None):
        """A new TrackerSHT; params as for sht_tracker.Tracker (a dict, or None)."""
        return TrackerSHT(params)

    def init(self, image, boundingBox):
        """Starts tracking; True. ValueError with the core's message when the frame or the box
        is refused (cv2's trackers raise cv2.error there)."""
        result = self._tracker.init(image, tuple(boundingBox))
        self.last_result = result
        if not result.ok:
            raise ValueError("TrackerSHT.init: " + result.error)
        self._bbox = _rect(result.box)
        return True

    def update(self, image):
        """(ok, bbox): the new box, or the last one with ok False."""
        result = self._tracker.update(image)
        self.last_result = result
        ok = result.ok and result.status in ("tracking", "low_confidence")
        if ok:
            self._bbox = _rect(result.box)
        return ok, self._bbox

    @property
    def tracker(self):
        """The sht_tracker.Tracker underneath (params, set_params, ...)."""
        return self._tracker


def _rect(box):
    # cv::Rect from Rect2d: each value rounded to the nearest whole pixel (ties to even, as cvRound).
    return tuple(int(round(v)) for v in box)


TrackerSHT_create = TrackerSHT.create
