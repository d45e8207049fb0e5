"""The SHT tracking core from Python, over numpy frames as cv2 gives them.

    from sht_tracker import Tracker
    t = Tracker()                      # or Tracker({"num_particles": 300, ...})
    r = t.init(frame0, (x, y, w, h))   # 0-based top-left
    r = t.update(frame)                # r.ok, r.error, r.status, r.confidence, r.box, r.corners

Tracker, MultiTracker, TrackResult, MultiTrackResult and AffineState are the core's classes
(sht_tracker._tracker, built on the exported portable core: core_build). TrackerSHT is a
cv2.Tracker-style wrapper. The generated ROS messages are in sht_tracker.msg.
"""
try:
    from ._tracker import (AffineState, MultiTracker, MultiTrackResult, Tracker, TrackResult,
                           core_build, default_params, frame_read_in_place, param_table,
                           warm_up)
except ImportError as _error:
    # Built without the compiled module (no pybind11): sht_tracker.msg and .cfg still import,
    # and asking for the tracker says why it is missing.
    _missing = _error

    def __getattr__(name):
        if name.startswith("__"):
            raise AttributeError(name)
        raise ImportError("sht_tracker.%s: the compiled module sht_tracker._tracker did not "
                          "load (%s)" % (name, _missing))
else:
    from .opencv_shim import TrackerSHT, TrackerSHT_create
