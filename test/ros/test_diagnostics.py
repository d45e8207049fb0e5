#!/usr/bin/python3
"""rostest: /diagnostics of the tracker (diagnostic_updater). The status task "tracker" is ERROR
without frames (before the first one and after ~diagnostics_timeout), OK or WARN from the last
frame's status while frames arrive, ERROR with the last error when frames are rejected, WARN when
most frames of a report are dropped; "<~track> topic status" gives the rate and stamp delay.

/sht_tracker  the standalone node, raw Image on /camera/image_raw, ~diagnostic_period 0.5 s,
              ~diagnostics_timeout 2 s
"""
import sys
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from sensor_msgs.msg import Image

import ros_test_utils as util
from ros_test_utils import bag_player
from sht_tracker.msg import TrackedObject

TASK = "sht_tracker: tracker"
TOPIC_TASK = "sht_tracker: /sht_tracker/track topic status"
LEVEL_OF_STATUS = {TrackedObject.STATUS_TRACKING: DiagnosticStatus.OK,
                   TrackedObject.STATUS_NO_TARGET: DiagnosticStatus.OK,
                   TrackedObject.STATUS_LOW_CONFIDENCE: DiagnosticStatus.WARN,
                   TrackedObject.STATUS_LOST: DiagnosticStatus.WARN}


def values(status):
    return dict((kv.key, kv.value) for kv in status.values)


class DiagnosticsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.frames, cls.truth = util.load_bundled_bag(30)
        cls.cond = threading.Condition()
        cls.reports = []  # (receipt time, {name: DiagnosticStatus})
        cls.sub = rospy.Subscriber("/diagnostics", DiagnosticArray, cls.keep, queue_size=100)
        cls.player = bag_player.FramePlayer("raw")
        assert cls.player.wait_for_tracker(60.0), "the node did not connect"

    @classmethod
    def keep(cls, msg):
        with cls.cond:
            cls.reports.append((time.time(), dict((s.name, s) for s in msg.status)))
            cls.cond.notify_all()

    def next_report(self, after, predicate=lambda r: True, timeout=10.0):
        """The first report received after time `after` whose statuses satisfy predicate."""
        deadline = time.time() + timeout
        with self.cond:
            while time.time() < deadline:
                for t, r in self.reports:
                    if t > after and TASK in r and predicate(r):
                        return r
                self.cond.wait(0.2)
        return None

    def now_stamped(self, frame):
        """Frames stamped now: the topic diagnostic measures the stamp's delay."""
        return bag_player.restamped(frame, rospy.Time.now().to_sec())

    def play(self, indices, track_id, init_at=None):
        last = None
        for k, i in enumerate(indices):
            frame = self.now_stamped(self.frames[i])
            if k == init_at:
                self.player.send_init(self.truth[self.frames[i].header.stamp], frame.header.stamp)
            self.player.publish(frame)
            last = self.player.wait_answer(frame.header.stamp, track_id, 120.0,
                                           (lambda m: m.init_frame) if k == init_at else None)
            self.assertIsNotNone(last, "no answer for frame %d" % i)
        return last

    def test_1_no_frames_since_start_up_is_an_error(self):
        r = self.next_report(0.0, lambda r: r[TASK].level == DiagnosticStatus.ERROR, 20.0)
        self.assertIsNotNone(r, "no ERROR report before the first frame")
        self.assertIn("no frame received since start-up", r[TASK].message)
        self.assertEqual(r[TASK].hardware_id, "none")

    def test_2_tracking_reports_the_status_and_the_counters(self):
        last = self.play(range(0, 12), 1, init_at=0)
        t = time.time()
        # The report after the last answer describes it.
        r = self.next_report(t, timeout=5.0)
        self.assertIsNotNone(r)
        status = r[TASK]
        v = values(status)
        self.assertEqual(status.level, LEVEL_OF_STATUS[last.status], status.message)
        if last.status == TrackedObject.STATUS_TRACKING:
            self.assertEqual(status.message, "tracking")
        self.assertEqual(int(v["frames received"]), last.frames_received)
        self.assertEqual(int(v["frames processed"]), last.frames_processed)
        self.assertEqual(int(v["frames dropped"]), last.frames_dropped)
        self.assertEqual(int(v["track id"]), last.track_id)
        self.assertEqual(v["last error"], "none")
        self.assertLess(float(v["seconds since last frame"]), 2.0)
        # The topic diagnostic: events and a delay of stamps taken now.
        self.assertIn(TOPIC_TASK, r)
        topic = values(r[TOPIC_TASK])
        self.assertGreater(int(topic["Events in window"]), 0)
        self.assertTrue(any("timestamp delay" in k for k in topic), topic)
        print("tracker status: level %d '%s'; topic: %s" % (status.level, status.message, topic))

    def test_3_rejected_frames_are_an_error_with_the_last_error(self):
        good = bag_player.to_image_msg(bag_player.decode(self.frames[12]),
                                       self.frames[12].header)
        bad = Image(header=good.header, height=good.height, width=good.width, encoding="32FC1",
                    step=good.width * 4, data=bytes(good.width * good.height * 4))
        bad = bag_player.restamped(bad, rospy.Time.now().to_sec())
        t = time.time()
        self.player.publish_image(bad)
        answer = self.player.wait_answer(bad.header.stamp, 0, 60.0)
        self.assertIsNotNone(answer)
        r = self.next_report(t, lambda r: r[TASK].level == DiagnosticStatus.ERROR, 5.0)
        self.assertIsNotNone(r, "no ERROR after a rejected frame")
        self.assertIn("1 frame rejected since the last report: image encoding '32FC1' is not "
                      "supported", r[TASK].message)
        self.assertIn("'32FC1' is not supported", values(r[TASK])["last error"])
        # Good frames again: the error is not repeated, the last error is kept as a value.
        self.play(range(13, 18), 1)
        t = time.time()
        r = self.next_report(t, timeout=5.0)
        self.assertNotIn("rejected", r[TASK].message)
        self.assertIn("'32FC1' is not supported", values(r[TASK])["last error"])

    def test_4_a_target_replaced_by_noise_warns(self):
        self.play(range(18, 20), 1)
        noise = np.random.RandomState(7).randint(0, 256, (6, 400, 720, 3)).astype(np.uint8)
        last = None
        for k in range(6):
            msg = bag_player.to_image_msg(noise[k], self.frames[20 + k].header)
            msg = bag_player.restamped(msg, rospy.Time.now().to_sec())
            self.player.publish_image(msg)
            last = self.player.wait_answer(msg.header.stamp, 1, 60.0)
            self.assertIsNotNone(last)
        self.assertIn(last.status, (TrackedObject.STATUS_LOW_CONFIDENCE, TrackedObject.STATUS_LOST))
        t = time.time()
        r = self.next_report(t, timeout=5.0)
        self.assertEqual(r[TASK].level, DiagnosticStatus.WARN, r[TASK].message)
        self.assertRegex(r[TASK].message, "^(low confidence|target lost)")

    def test_5_most_frames_dropped_warns(self):
        t = time.time()
        stamp = rospy.Time.now().to_sec()
        burst = [bag_player.restamped(self.frames[i % 30], stamp + 0.001 * i) for i in range(60)]
        images = [bag_player.to_image_msg(bag_player.decode(f), f.header) for f in burst]
        for msg in images:
            self.player.publish_image(msg)
            time.sleep(0.002)
        self.assertIsNotNone(self.player.wait_answer(images[-1].header.stamp, 0, 60.0))
        r = self.next_report(t, lambda r: "dropped" in r[TASK].message, 5.0)
        self.assertIsNotNone(r, "no report of the dropped frames")
        self.assertIn(r[TASK].level, (DiagnosticStatus.WARN, DiagnosticStatus.ERROR))
        self.assertIn("of the frames since the last report dropped", r[TASK].message)

    def test_6_no_frames_for_the_timeout_is_an_error(self):
        t = time.time()
        r = self.next_report(t, lambda r: r[TASK].level == DiagnosticStatus.ERROR, 10.0)
        self.assertIsNotNone(r)
        self.assertRegex(r[TASK].message, r"^no frame received for [0-9.]+ s \(~diagnostics_timeout 2 s\)")
        self.assertGreaterEqual(time.time() - t, 1.5)  # not before the timeout


if __name__ == "__main__":
    rospy.init_node("test_diagnostics")
    rostest.rosrun("sht_tracker", "diagnostics", DiagnosticsTest, sys.argv)
