"""The SHT tracking core from Python, over numpy frames as cv2 gives them.

    from sht_tracker import Tracker
    t = Tracker()                      # or Tracker({"num_particles": 300, ...})
    r = t.init(frame0, (x, y, w, h))   # 0-based top-left
    r = t.update(frame)                # r.ok, r.error, r.status, r.confidence, r.box, r.corners

Tracker, MultiTracker, TrackResult, MultiTrackResult and AffineState are the core's classes
(sht_tracker._tracker, built on the exported portable core: core_build). TrackerSHT is a
cv2.Tracker-style wrapper. The generated ROS messages are in sht_tracker.msg.
"""
from ._tracker import (AffineState, MultiTracker, MultiTrackResult, Tracker, TrackResult,
                       core_build, default_params, frame_read_in_place, param_table, warm_up)
from .opencv_shim import TrackerSHT, TrackerSHT_create
