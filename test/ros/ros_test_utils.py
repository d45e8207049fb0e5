"""Shared by the rostest nodes: the bag player of scripts/ and a few checks."""
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts"))

import bag_player  # noqa: E402  (scripts/bag_player.py)
import rosgraph  # noqa: E402
import rospy  # noqa: E402
from sht_tracker.msg import TrackedObject  # noqa: E402


def load_bundled_bag(max_frames=0):
    """Frames and ground truth of the bag named by the ~bag parameter."""
    return bag_player.load_bag(rospy.get_param("~bag"), "/camera/image_raw", max_frames)


def track_box(msg):
    """The box a TrackedObject reports (None without a target)."""
    if msg is None or msg.status == TrackedObject.STATUS_NO_TARGET:
        return None
    return (msg.box.x, msg.box.y, msg.box.width, msg.box.height)


def iou(a, b):
    """Intersection over union of x, y, w, h boxes; 0 when either has no area, as metrics.cpp
    (the tools score with sht_score; the rostests check single answers)."""
    if a is None or b is None or not (a[2] > 0 and a[3] > 0 and b[2] > 0 and b[3] > 0):
        return 0.0
    x0, y0 = max(a[0], b[0]), max(a[1], b[1])
    x1, y1 = min(a[0] + a[2], b[0] + b[2]), min(a[1] + a[3], b[1] + b[3])
    inter = max(0.0, x1 - x0) * max(0.0, y1 - y0)
    union = a[2] * a[3] + b[2] * b[3] - inter
    return inter / union if union > 0 else 0.0


def mean_iou(results, frames, truth):
    """Mean IoU of the answers' boxes against the ground truth (frames with ground truth)."""
    scores = [iou(track_box(msg), truth[f.header.stamp])
              for msg, f in zip(results, frames) if f.header.stamp in truth]
    return sum(scores) / len(scores)


def wait_until_unsubscribed(topics, timeout=10.0):
    """Waits until the master lists no subscriber of `topics`, then lets the publisher's links
    close (a publisher counts a subscriber until its connection drops)."""
    master = rosgraph.Master(rospy.get_name())
    deadline = time.time() + timeout
    while time.time() < deadline:
        _, subs, _ = master.getSystemState()
        if not any(name in topics and nodes for name, nodes in subs):
            time.sleep(1.0)
            return True
        time.sleep(0.1)
    return False
