#!/usr/bin/python3
"""Plays a bag made by make_bag.py through the tracker nodelet, frame by frame (lock-step).

Unlike `rosbag play`, it waits for the tracker's answer to each frame before sending the next
(~wait, default true), so every frame is tracked whatever the machine's load; with
~wait:=false it publishes at ~rate Hz and the tracker drops what it cannot keep up with.
The tracker is initialised from the bag's /groundtruth box of frame ~init_frame, sent on the
init topic stamped like that frame (so it exercises the nodelet's stamped-init buffer).

Private parameters:
  ~bag              bag file (required)
  ~bag_topic        base image topic in the bag (default /camera/image_raw)
  ~image_topic      base topic to publish on (default: ~bag_topic)
  ~mode             compressed (CompressedImage on <image_topic>/compressed, the JPEG bytes as
                    recorded) or raw (decoded to bgr8/mono8 sensor_msgs/Image on <image_topic>)
  ~init_topic       default /sht_tracker/init
  ~track_topic      default /sht_tracker/track
  ~init_frame       default 0; -1: send no init
  ~wait, ~rate      see above (rate default 10)
  ~timeout          seconds to wait for one frame's answer (default 60)
  ~max_frames       0 = all
  ~output_summary   file for the timing line ('' = none)
  ~wait_for_subscribers  node names (list) that must subscribe to a topic before the first
                    frame, e.g. a rosbag recorder of the track, so that they miss nothing

It records nothing itself: launch/demo.launch records ~track with rosbag record and the overlay
with image_view's video_recorder, and sht_score scores the recorded track.

The last line printed is key=value pairs: frames, ms_per_frame and ms_<stage> (core time per
tracked frame, every stage the messages name, by name), node_ms (decode + track + publish in the
nodelet), latency_ms, latency_median_ms and latency_p95_ms (from publishing a frame to receiving
its track: the end-to-end latency, mean, median and 95th percentile), tracked (frames with a target), dropped and
rejected (the nodelet's counters).
"""
import math
import sys
import threading
import time

import cv2
import numpy as np
import rosbag
import rosgraph
import rospy
from geometry_msgs.msg import Point32, PolygonStamped
from sensor_msgs.msg import CompressedImage, Image

from sht_tracker.msg import TrackedObject

def load_bag(path, bag_topic, max_frames=0):
    """Frames (CompressedImage, in bag order) and ground truth {stamp: (x, y, w, h) 0-based}."""
    frames, truth = [], {}
    with rosbag.Bag(path) as bag:
        for topic, msg, _ in bag.read_messages(topics=[bag_topic + "/compressed", "/groundtruth"]):
            if topic == "/groundtruth":
                p = msg.polygon.points
                x0, x1 = sorted((p[0].x, p[1].x))
                y0, y1 = sorted((p[0].y, p[1].y))
                truth[msg.header.stamp] = (x0, y0, x1 - x0, y1 - y0)
            elif not max_frames or len(frames) < max_frames:
                frames.append(msg)
    if not frames:
        raise RuntimeError("no %s/compressed frames in %s" % (bag_topic, path))
    return frames, truth


def decode(compressed):
    image = cv2.imdecode(np.frombuffer(compressed.data, np.uint8), cv2.IMREAD_UNCHANGED)
    if image is None:
        raise RuntimeError("frame %d cannot be decoded" % compressed.header.seq)
    if image.dtype != np.uint8:
        image = (image.astype(np.float64) / 257.0).round().astype(np.uint8)
    if image.ndim == 3 and image.shape[2] == 4:
        image = cv2.cvtColor(image, cv2.COLOR_BGRA2BGR)
    return image


def to_image_msg(image, header, encoding=None):
    msg = Image()
    msg.header = header
    msg.height, msg.width = image.shape[:2]
    msg.encoding = encoding or ("mono8" if image.ndim == 2 else "bgr8")
    msg.step = image.strides[0]
    msg.data = image.tobytes()
    return msg


def restamped(msg, seconds):
    """A copy of an image message with header.stamp = `seconds`."""
    out = type(msg)()
    for slot in msg.__slots__:
        setattr(out, slot, getattr(msg, slot))
    out.header = type(msg.header)(seq=msg.header.seq, stamp=rospy.Time.from_sec(seconds),
                                  frame_id=msg.header.frame_id)
    return out


def shifted(frames, truth, offset):
    """Frames and ground truth with every stamp moved by `offset` seconds: a replay of the same
    bag then never meets its earlier stamps in the tracker's frame buffer."""
    out = [restamped(f, f.header.stamp.to_sec() + offset) for f in frames]
    moved = dict((o.header.stamp, truth[f.header.stamp]) for f, o in zip(frames, out)
                 if f.header.stamp in truth)
    return out, moved


def box_polygon(box, stamp, frame_id=""):
    x, y, w, h = box
    msg = PolygonStamped()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.polygon.points = [Point32(x, y, 0.0), Point32(x + w, y + h, 0.0)]
    return msg


class FramePlayer(object):
    """Publishes frames and inits, and collects the tracker's TrackedObject answers by stamp."""

    def __init__(self, mode="compressed", image_topic="/camera/image_raw",
                 init_topic="/sht_tracker/init", track_topic="/sht_tracker/track"):
        if mode not in ("compressed", "raw"):
            raise ValueError("mode must be compressed or raw, not %r" % mode)
        self.mode = mode
        self._cond = threading.Condition()
        self._answers = {}   # stamp -> [(receipt wall time, TrackedObject)]
        self._sent = {}      # stamp -> wall time of publishing
        self.latencies = []  # seconds, one per answered frame
        if mode == "compressed":
            self.image_pub = rospy.Publisher(image_topic + "/compressed", CompressedImage,
                                             queue_size=100)
        else:
            self.image_pub = rospy.Publisher(image_topic, Image, queue_size=100)
        self.init_pub = rospy.Publisher(init_topic, PolygonStamped, queue_size=10)
        self.track_sub = rospy.Subscriber(track_topic, TrackedObject, self._on_track,
                                          queue_size=1000, tcp_nodelay=True)

    def _on_track(self, msg):
        now = time.time()
        with self._cond:
            answers = self._answers.setdefault(msg.header.stamp, [])
            if not answers and msg.header.stamp in self._sent:
                self.latencies.append(now - self._sent[msg.header.stamp])
            answers.append((now, msg))
            self._cond.notify_all()

    def wait_for_tracker(self, timeout=30.0):
        """Waits until the tracker subscribes to the image and init topics and we to its track."""
        deadline = time.time() + timeout
        while time.time() < deadline and not rospy.is_shutdown():
            if (self.image_pub.get_num_connections() > 0 and
                    self.init_pub.get_num_connections() > 0 and
                    self.track_sub.get_num_connections() > 0):
                return True
            time.sleep(0.05)
        return False

    def publish(self, compressed):
        """Publishes one frame (a CompressedImage from the bag) in the player's mode."""
        if self.mode == "compressed":
            msg = compressed
        else:
            msg = to_image_msg(decode(compressed), compressed.header)
        with self._cond:
            self._sent[msg.header.stamp] = time.time()
        self.image_pub.publish(msg)

    def publish_image(self, msg):
        """Publishes a prepared sensor_msgs/Image or CompressedImage as is."""
        with self._cond:
            self._sent[msg.header.stamp] = time.time()
        self.image_pub.publish(msg)

    def send_init(self, box, stamp):
        self.init_pub.publish(box_polygon(box, stamp))

    def wait_answer(self, stamp, min_track_id=0, timeout=60.0, predicate=None):
        """The newest answer for `stamp` with track_id >= min_track_id (and predicate), or None
        after `timeout` seconds."""
        deadline = time.time() + timeout
        with self._cond:
            while not rospy.is_shutdown():
                for _, msg in reversed(self._answers.get(stamp, [])):
                    if msg.track_id >= min_track_id and (predicate is None or predicate(msg)):
                        return msg
                left = deadline - time.time()
                if left <= 0:
                    return None
                self._cond.wait(min(left, 0.2))
        return None

    def answer(self, stamp):
        """The newest answer received for `stamp` (None if none)."""
        with self._cond:
            answers = self._answers.get(stamp, [])
            return answers[-1][1] if answers else None

    def answers(self, stamp):
        with self._cond:
            return [m for _, m in self._answers.get(stamp, [])]

    def forget(self):
        with self._cond:
            self._answers.clear()
            self._sent.clear()
            self.latencies = []


def play_sequence(player, frames, truth, init_frame=0, wait=True, rate=10.0, timeout=60.0,
                  on_frame=None):
    """Plays every frame, initialising at `init_frame` from its ground truth; returns the
    answer per frame (None where none came). `on_frame(i, msg)` runs after each answer (wait
    mode), e.g. to change a parameter mid-run."""
    results = [None] * len(frames)
    track_id = 0
    period = 1.0 / rate if rate > 0 else 0.0
    next_time = time.time()
    for i, frame in enumerate(frames):
        if rospy.is_shutdown():
            break
        stamp = frame.header.stamp
        if i == init_frame:
            if stamp not in truth:
                raise RuntimeError("frame %d has no ground-truth box to initialise from" % i)
            # Sent before the frame: the nodelet applies it to the frame with this stamp.
            player.send_init(truth[stamp], stamp)
            track_id = None  # the next answer tells the new id
        player.publish(frame)
        if wait:
            if track_id is None:
                msg = player.wait_answer(stamp, 1, timeout, lambda m: m.init_frame)
                if msg is not None:
                    track_id = msg.track_id
            else:
                msg = player.wait_answer(stamp, track_id, timeout)
            if msg is None:
                raise RuntimeError("no track for frame %d (stamp %.6f) within %g s" %
                                   (i, stamp.to_sec(), timeout))
            results[i] = msg
            if on_frame is not None:
                on_frame(i, msg)
        else:
            next_time += period
            time.sleep(max(0.0, next_time - time.time()))
    if not wait:
        # Collect what came; the last frames may still be in work.
        last = frames[-1].header.stamp
        player.wait_answer(last, 0, min(timeout, 10.0))
        for i, frame in enumerate(frames):
            results[i] = player.answer(frame.header.stamp)
    return results


def summary_line(results, player):
    """key=value timing and counter line (see the module doc)."""
    stage_sum = {}  # stage -> ms over the timed frames
    total, node, timed = 0.0, 0.0, 0
    tracked = 0
    last = None
    for msg in results:
        if msg is None:
            continue
        last = msg
        if msg.status != TrackedObject.STATUS_NO_TARGET:
            tracked += 1
        if msg.init_frame or msg.error or msg.status == TrackedObject.STATUS_NO_TARGET:
            continue
        for name, ms in zip(msg.stage_names, msg.stage_ms):
            if name == "total":
                total += ms
            else:
                stage_sum[name] = stage_sum.get(name, 0.0) + ms
        node += msg.processing_ms
        timed += 1
    n = max(timed, 1)
    lat = sorted(player.latencies)
    p95 = lat[min(len(lat) - 1, int(math.ceil(0.95 * len(lat))) - 1)] if lat else float("nan")
    median = 0.5 * (lat[(len(lat) - 1) // 2] + lat[len(lat) // 2]) if lat else float("nan")
    parts = ["frames=%d" % len(results), "ms_per_frame=%.4f" % (total / n)]
    parts += ["ms_%s=%.4f" % (s, ms / n) for s, ms in sorted(stage_sum.items())]
    parts += ["node_ms=%.4f" % (node / n),
              "latency_ms=%.4f" % (1e3 * sum(lat) / len(lat) if lat else float("nan")),
              "latency_median_ms=%.4f" % (1e3 * median),
              "latency_p95_ms=%.4f" % (1e3 * p95),
              "tracked=%d" % tracked,
              "dropped=%d" % (last.frames_dropped if last else 0),
              "rejected=%d" % (last.frames_rejected if last else 0)]
    return " ".join(parts)


def wait_for_subscribers(nodes, timeout):
    """Waits until every node in `nodes` subscribes to a topic."""
    master = rosgraph.Master(rospy.get_name())
    deadline = time.time() + timeout
    while time.time() < deadline and not rospy.is_shutdown():
        _, subscriptions, _ = master.getSystemState()
        have = set()
        for _, subscribers in subscriptions:
            have.update(subscribers)
        if all(n in have for n in nodes):
            return True
        time.sleep(0.1)
    return False


def main():
    rospy.init_node("sht_bag_player")
    bag = rospy.get_param("~bag")
    bag_topic = rospy.get_param("~bag_topic", "/camera/image_raw")
    image_topic = rospy.get_param("~image_topic", bag_topic)
    mode = rospy.get_param("~mode", "compressed")
    init_frame = int(rospy.get_param("~init_frame", 0))
    wait = bool(rospy.get_param("~wait", True))
    rate = float(rospy.get_param("~rate", 10.0))
    timeout = float(rospy.get_param("~timeout", 60.0))
    frames, truth = load_bag(bag, bag_topic, int(rospy.get_param("~max_frames", 0)))

    player = FramePlayer(mode, image_topic, rospy.get_param("~init_topic", "/sht_tracker/init"),
                         rospy.get_param("~track_topic", "/sht_tracker/track"))
    if not player.wait_for_tracker(timeout):
        rospy.logfatal("the tracker did not connect within %g s", timeout)
        sys.exit(1)
    others = list(rospy.get_param("~wait_for_subscribers", []))
    if others and not wait_for_subscribers(others, timeout):
        rospy.logfatal("%s did not subscribe within %g s", others, timeout)
        sys.exit(1)
    rospy.loginfo("playing %d frames of %s (%s, %s)", len(frames), bag, mode,
                  "frame by frame" if wait else "%g Hz" % rate)
    try:
        results = play_sequence(player, frames, truth, init_frame, wait, rate, timeout)
    except RuntimeError as e:
        rospy.logfatal(str(e))
        sys.exit(1)
    line = summary_line(results, player)
    summary_path = rospy.get_param("~output_summary", "")
    if summary_path:
        with open(summary_path, "w") as f:
            f.write(line + "\n")
    print(line)
    sys.stdout.flush()


if __name__ == "__main__":
    main()
