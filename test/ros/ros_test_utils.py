"""Shared by the rostest nodes: the bag player of scripts/ and a few checks."""
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts"))

import bag_player  # noqa: E402  (scripts/bag_player.py)
import rosgraph  # noqa: E402
import rospy  # noqa: E402


def load_bundled_bag(max_frames=0):
    """Frames and ground truth of the bag named by the ~bag parameter."""
    return bag_player.load_bag(rospy.get_param("~bag"), "/camera/image_raw", max_frames)


def mean_iou(results, frames, truth):
    """Mean IoU of the answers' boxes against the ground truth (frames with ground truth)."""
    scores = [bag_player.iou(bag_player.track_box(msg), truth[f.header.stamp])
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
