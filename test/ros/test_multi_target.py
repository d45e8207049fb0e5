#!/usr/bin/python3
"""rostest: two targets in one nodelet (~init for target 1, ~add_target for target 2, ~tracks),
on a bag made here from the bundled Jogging excerpt (two runners over the same 60 frames).

/sht_tracker        the standalone node, CompressedImage on /camera/image_raw/compressed: both
                    runners together
/sht_tracker_alone  the same on /camera_b/image_raw/compressed: each runner alone, for the
                    boxes a target must get among others (the core promises the same boxes)

The bag (scripts/make_bag.py, the JPEG bytes unchanged) is written into a temporary folder at
start-up: nothing large is committed.
"""
import copy
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Point32
from std_msgs.msg import UInt32
from sensor_msgs.msg import Image
from std_srvs.srv import Empty

import ros_test_utils as util
from ros_test_utils import bag_player
from sht_tracker.msg import TargetInit, TrackedObject, TrackedObjectArray

ROOT = os.path.dirname(os.path.dirname(util.HERE))
JOGGING = os.path.join(ROOT, "test", "data", "sequences", "Jogging_occlusion")
NO_TARGET = TrackedObject.STATUS_NO_TARGET
TASK = "sht_tracker: tracker"

sys.path.insert(0, os.path.join(ROOT, "scripts"))
import make_bag  # noqa: E402  (scripts/make_bag.py: parse_boxes)


def make_jogging_bag(folder):
    """Frames and runner 1's ground truth (from the bag), runner 2's by frame index (0-based)."""
    path = os.path.join(folder, "jogging.bag")
    r = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "make_bag.py"),
                        "--sequence", JOGGING, "--output", path, "--rate", "25"],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    assert r.returncode == 0, r.stdout
    frames, truth1 = bag_player.load_bag(path, "/camera/image_raw")
    truth2 = [(b[0] - 1.0, b[1] - 1.0, b[2], b[3]) if b else None
              for b in make_bag.parse_boxes(os.path.join(JOGGING, "groundtruth_rect.2.txt"))]
    return frames, [truth1[f.header.stamp] for f in frames], truth2


class ArrayCollector(object):
    """The ~tracks arrays of a node, by stamp, in order of receipt."""

    def __init__(self, topic):
        self._cond = threading.Condition()
        self._arrays = {}
        self.sub = rospy.Subscriber(topic, TrackedObjectArray, self._on_array, queue_size=1000,
                                    tcp_nodelay=True)

    def _on_array(self, msg):
        with self._cond:
            self._arrays.setdefault(msg.header.stamp, []).append(msg)
            self._cond.notify_all()

    def wait(self, stamp, predicate=lambda a: True, timeout=120.0):
        """The first array for `stamp` that satisfies predicate, or None after `timeout`."""
        deadline = time.time() + timeout
        with self._cond:
            while not rospy.is_shutdown():
                for a in self._arrays.get(stamp, []):
                    if predicate(a):
                        return a
                left = deadline - time.time()
                if left <= 0:
                    return None
                self._cond.wait(min(left, 0.2))
        return None

    def arrays(self, stamp):
        with self._cond:
            return list(self._arrays.get(stamp, []))


def first_answer(collector, stamp):
    """The array that answered `stamp` on arrival (retracked false)."""
    return collector.wait(stamp, lambda a: not a.retracked)


def ids(array):
    return [o.target_id for o in array.objects]


def obj(array, target_id):
    for o in array.objects:
        if o.target_id == target_id:
            return o
    return None


def same_seq(msg, like):
    """A copy of `msg` with the header seq of `like`."""
    out = copy.deepcopy(msg)
    out.header.seq = like.header.seq
    return out


def polygon(box):
    x, y, w, h = box
    return [Point32(x, y, 0.0), Point32(x + w, y + h, 0.0)]


class MultiTargetTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder = tempfile.mkdtemp(prefix="sht_multi_target_")
        cls.frames, cls.truth1, cls.truth2 = make_jogging_bag(cls.folder)
        assert len(cls.frames) == 60, len(cls.frames)
        cls.player = bag_player.FramePlayer("compressed", "/camera/image_raw",
                                            "/sht_tracker/init", "/sht_tracker/track")
        cls.tracks = ArrayCollector("/sht_tracker/tracks")
        cls.add_pub = rospy.Publisher("/sht_tracker/add_target", TargetInit, queue_size=10)
        cls.remove_pub = rospy.Publisher("/sht_tracker/remove_target", UInt32, queue_size=10)
        cls.alone = bag_player.FramePlayer("compressed", "/camera_b/image_raw",
                                           "/sht_tracker_alone/init", "/sht_tracker_alone/track")
        cls.diag_cond = threading.Condition()
        cls.reports = []
        cls.diag_sub = rospy.Subscriber("/diagnostics", DiagnosticArray, cls.keep_report,
                                        queue_size=100)
        assert cls.player.wait_for_tracker(60.0), "/sht_tracker did not connect"
        assert cls.alone.wait_for_tracker(60.0), "/sht_tracker_alone did not connect"
        deadline = time.time() + 60.0
        while time.time() < deadline and not (
                cls.add_pub.get_num_connections() and cls.remove_pub.get_num_connections() and
                cls.tracks.sub.get_num_connections()):
            time.sleep(0.05)
        assert cls.add_pub.get_num_connections() and cls.remove_pub.get_num_connections()
        assert cls.tracks.sub.get_num_connections()

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.folder, ignore_errors=True)

    @classmethod
    def keep_report(cls, msg):
        with cls.diag_cond:
            for s in msg.status:
                if s.name == TASK:
                    cls.reports.append((time.time(), dict((kv.key, kv.value) for kv in s.values)))
            cls.diag_cond.notify_all()

    def report_after(self, after, predicate, timeout=10.0):
        deadline = time.time() + timeout
        with self.diag_cond:
            while time.time() < deadline:
                for t, values in self.reports:
                    if t > after and predicate(values):
                        return values
                self.diag_cond.wait(0.2)
        return None

    def add_target(self, target_id, points, stamp=rospy.Time()):
        msg = TargetInit()
        msg.header.stamp = stamp
        msg.id = target_id
        msg.polygon.points = points
        self.add_pub.publish(msg)

    def play_alone(self, start, truth, offset):
        """Boxes of one runner tracked alone from frame `start` (restamped by `offset` s so the
        node's buffer never meets earlier stamps), by frame index."""
        rospy.wait_for_service("/sht_tracker_alone/stop", 60.0)
        rospy.ServiceProxy("/sht_tracker_alone/stop", Empty)()
        frames = [bag_player.restamped(f, f.header.stamp.to_sec() + offset)
                  for f in self.frames[start:]]
        t = dict((f.header.stamp, truth[start + i]) for i, f in enumerate(frames))
        results = bag_player.play_sequence(self.alone, frames, t, 0)
        return dict((start + i, util.track_box(m)) for i, m in enumerate(results))

    def test_1_two_targets_added_removed_and_a_bad_request(self):
        frames, p = self.frames, self.player
        stamp = [f.header.stamp for f in frames]
        alone1 = self.play_alone(0, self.truth1, 1000.0)
        alone2 = self.play_alone(5, self.truth2, 2000.0)

        # Target 1 by ~init on frame 0; frames 0..10 with it alone.
        p.send_init(self.truth1[0], stamp[0])
        time.sleep(0.5)  # its own connection: let it arrive before the frame
        for i in range(11):
            p.publish(frames[i])
            self.assertIsNotNone(p.wait_answer(stamp[i], 1, 120.0), "frame %d" % i)
        # Target 2 by ~add_target stamped with frame 5, in the buffer: frames 5..10 are tracked
        # again for target 2 alone (second arrays holding it only; no second ~track answers).
        self.add_target(2, polygon(self.truth2[5]), stamp[5])
        retracked = {}
        for i in range(5, 11):
            a = self.tracks.wait(stamp[i], lambda a: a.retracked)
            self.assertIsNotNone(a, "frame %d was not tracked again for target 2" % i)
            self.assertEqual(ids(a), [2], "frame %d" % i)
            self.assertTrue(a.objects[0].retracked)
            self.assertEqual(a.objects[0].init_frame, i == 5)
            retracked[i] = util.track_box(a.objects[0])
        # Removal of target 2 before frame 40; an unknown id and two bad add_target requests
        # before frame 45.
        for i in range(11, 60):
            if i == 40:
                self.remove_pub.publish(UInt32(2))
                time.sleep(0.5)  # its own connection: let it arrive before the frame
            if i == 45:
                self.remove_pub.publish(UInt32(7))
                self.add_target(0, polygon(self.truth2[45]))
                self.add_target(3, polygon(self.truth2[45])[:1] + polygon(self.truth2[45]))
                time.sleep(0.5)
            p.publish(frames[i])
            self.assertIsNotNone(p.wait_answer(stamp[i], 1, 120.0), "frame %d" % i)
        time.sleep(0.5)

        track = [p.answers(s) for s in stamp]
        arrays = [first_answer(self.tracks, s) for s in stamp]
        # An unstamped request applies to the next frame after it arrives: on a loaded machine
        # one or two frames later than sent.
        removed = min(i for i in range(40, 60) if 2 not in ids(arrays[i]))
        self.assertLessEqual(removed, 42)
        for i in range(60):
            a = arrays[i]
            self.assertIsNotNone(a, "no ~tracks for frame %d" % i)
            # One first answer per frame on each topic; ~track has no second answers.
            self.assertEqual(len(track[i]), 1, "frame %d" % i)
            self.assertEqual(len([x for x in self.tracks.arrays(stamp[i]) if not x.retracked]), 1)
            # Target 1's message is the same on ~track and in ~tracks (but for header.seq,
            # which the publisher numbers per topic), and gets the boxes it gets alone.
            self.assertIsNotNone(obj(a, 1), "frame %d" % i)
            self.assertEqual(same_seq(track[i][0], obj(a, 1)), obj(a, 1), "frame %d" % i)
            self.assertEqual(track[i][0].target_id, 1)
            self.assertEqual(util.track_box(track[i][0]), alone1[i], "frame %d" % i)
            self.assertEqual(ids(a), [1, 2] if 11 <= i < removed else [1], "frame %d" % i)
            for o in a.objects:
                self.assertEqual(o.header.stamp, stamp[i])
                self.assertEqual(o.error, "")
                self.assertEqual(o.track_id, 1)
            if 11 <= i < removed:
                self.assertFalse(obj(a, 2).init_frame)
                self.assertEqual(util.track_box(obj(a, 2)), alone2[i], "target 2, frame %d" % i)
        for i in range(5, 11):
            self.assertEqual(retracked[i], alone2[i], "target 2, re-tracked frame %d" % i)
        # Two targets, not one twice: target 2 starts on runner 2's box, away from target 1.
        for got, want in zip(retracked[5], self.truth2[5]):
            self.assertAlmostEqual(got, want, places=3)
        self.assertLess(util.iou(retracked[5], alone1[5]), 0.1)
        # The mean IoUs are the single-target figures (same boxes, checked above). The tracker
        # loses runner 2 within a few frames of this excerpt, alone too (the core's figure).
        miou1 = sum(util.iou(alone1[i], self.truth1[i]) for i in range(60)) / 60.0
        last2 = removed - 1
        miou2 = sum(util.iou(alone2[i], self.truth2[i]) for i in range(5, removed)) / (last2 - 4.0)
        print("mean IoU: target 1 %.3f (frames 0-59), target 2 %.3f (frames 5-%d)" %
              (miou1, miou2, last2))

        # The bad requests: each said once, on a first answer after it; target 1 tracks on, and
        # ~track says nothing of other targets' requests.
        init_errors = [(i, a.init_error) for i, a in enumerate(arrays) if a.init_error]
        remove_errors = [(i, a.remove_error) for i, a in enumerate(arrays) if a.remove_error]
        self.assertTrue(all(45 <= i <= 47 for i, _ in init_errors + remove_errors),
                        (init_errors, remove_errors))
        self.assertEqual("; ".join(e for _, e in init_errors),
                         "target 0: target id 0 is not valid (ids are 1 .. 2147483647); "
                         "target 3: init polygon has 3 points; expected 2 (opposite box corners) "
                         "or 4 (corners TL, TR, BR, BL)")
        self.assertEqual(remove_errors, [(remove_errors[0][0], "no target 7 to remove (targets: 1)")])
        for m in track[44:]:
            self.assertEqual(m[0].init_error, "")
            self.assertNotEqual(m[0].status, NO_TARGET)

        report = self.report_after(time.time(), lambda v: "last remove error" in v)
        self.assertIsNotNone(report, "no diagnostics report")
        self.assertEqual(report["targets"], "1")
        self.assertIn("target 1", report)
        self.assertNotIn("target 2", report)
        self.assertEqual(report["last remove error"], "no target 7 to remove (targets: 1)")
        self.assertEqual(report["last init error"],
                         "target 3: init polygon has 3 points; expected 2 (opposite box corners) "
                         "or 4 (corners TL, TR, BR, BL)")

    def test_2_targets_on_one_frame_together_debug_target_and_stop(self):
        p = self.player
        frames = [bag_player.restamped(f, f.header.stamp.to_sec() + 3000.0)
                  for f in self.frames[:6]]
        stamp = [f.header.stamp for f in frames]
        # Both on frame 0, before it arrives: one first answer initialises both; target 2's
        # re-initialisation (it was removed) counts as its second init.
        p.send_init(self.truth1[0], stamp[0])
        self.add_target(2, polygon(self.truth2[0]), stamp[0])
        t = time.time()
        time.sleep(0.5)
        p.publish(frames[0])
        a = first_answer(self.tracks, stamp[0])
        self.assertIsNotNone(a)
        self.assertEqual(ids(a), [1, 2])
        self.assertTrue(all(o.init_frame for o in a.objects))
        self.assertEqual([o.track_id for o in a.objects], [2, 2])
        p.publish(frames[1])
        a = first_answer(self.tracks, stamp[1])
        self.assertEqual(ids(a), [1, 2])
        self.assertTrue(all(o.status != NO_TARGET for o in a.objects))
        report = self.report_after(t, lambda v: v.get("targets") == "2")
        self.assertIsNotNone(report, "diagnostics never counted two targets")
        self.assertRegex(report["target 2"], r"^(tracking|low_confidence|lost), confidence [0-9.]+, track 2$")
        # ~debug_target 2, set live: the saliency image is target 2's, the overlay everyone's.
        rospy.set_param("/sht_tracker/debug_target", 2)
        images = []
        subs = [rospy.Subscriber("/sht_tracker/debug/" + name, Image,
                                 lambda m, n=name: images.append((n, m.header.stamp)))
                for name in ("saliency", "overlay")]
        deadline = time.time() + 30.0
        while time.time() < deadline and not all(s.get_num_connections() for s in subs):
            time.sleep(0.05)
        time.sleep(0.5)  # the node's side of the connections
        saliency_of, bit_stamps = [], set()
        for f in frames[2:4]:
            p.publish(f)
            a = first_answer(self.tracks, f.header.stamp)
            self.assertEqual(ids(a), [1, 2])
            for o in a.objects:
                self.assertTrue(o.debug_published & TrackedObject.DEBUG_OVERLAY)
                if o.debug_published & TrackedObject.DEBUG_SALIENCY:
                    saliency_of.append(o.target_id)
                    bit_stamps.add(f.header.stamp)
        self.assertIn(2, saliency_of)
        self.assertNotIn(1, saliency_of)
        # The images said published are the ones received (the newest within a few seconds).
        deadline = time.time() + 10.0
        while time.time() < deadline and ("saliency", max(bit_stamps)) not in images:
            time.sleep(0.05)
        for s in subs:
            s.unregister()
        received = set(t for n, t in images if n == "saliency")
        self.assertIn(max(bit_stamps), received)
        self.assertTrue(received <= bit_stamps, (received, bit_stamps))
        rospy.set_param("/sht_tracker/debug_target", 1)
        # ~stop removes both: an empty array, target 1 NO_TARGET on ~track.
        rospy.ServiceProxy("/sht_tracker/stop", Empty)()
        p.publish(frames[4])
        a = first_answer(self.tracks, stamp[4])
        self.assertEqual(ids(a), [])
        self.assertEqual(p.wait_answer(stamp[4], 0, 120.0).status, NO_TARGET)
        # Removing a target already gone is reported, not ignored.
        self.remove_pub.publish(UInt32(2))
        time.sleep(0.5)
        p.publish(frames[5])
        a = first_answer(self.tracks, stamp[5])
        self.assertEqual(a.remove_error, "no target 2 to remove (targets: none)")


if __name__ == "__main__":
    rospy.init_node("test_multi_target")
    rostest.rosrun("sht_tracker", "multi_target", MultiTargetTest, sys.argv)
