#!/usr/bin/python3
"""rostest: raw sensor_msgs/Image input, and the debug images computed and published only
while subscribed (TrackedObject.debug_published says which ones were made for each frame)."""
import sys
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import PolygonStamped
from sensor_msgs.msg import Image

import ros_test_utils as util
from ros_test_utils import bag_player
from sht_tracker.msg import TrackedObject

DEBUG_TOPICS = {
    "/sht_tracker/debug/overlay": ("bgr8", TrackedObject.DEBUG_OVERLAY),
    "/sht_tracker/debug/saliency": ("mono8", TrackedObject.DEBUG_SALIENCY),
    "/sht_tracker/debug/superpixels": ("bgr8", TrackedObject.DEBUG_SUPERPIXELS),
}
ALL_BITS = (TrackedObject.DEBUG_OVERLAY | TrackedObject.DEBUG_SALIENCY |
            TrackedObject.DEBUG_SUPERPIXELS)


class DebugTopicsTest(unittest.TestCase):
    def play(self, player, frames, first, last, track_id):
        answers = []
        for i in range(first, last):
            player.publish(frames[i])
            msg = player.wait_answer(frames[i].header.stamp, track_id, 120.0)
            self.assertIsNotNone(msg, "no answer for frame %d" % i)
            answers.append(msg)
        return answers

    def test_debug_images_only_while_subscribed(self):
        frames, truth = util.load_bundled_bag(36)
        player = bag_player.FramePlayer("raw")
        self.assertTrue(player.wait_for_tracker(60.0), "the tracker did not connect")
        results = bag_player.play_sequence(player, frames[:12], truth, init_frame=0)
        track_id = results[0].track_id
        for r in results:
            self.assertEqual(r.error, "")
            self.assertNotEqual(r.status, TrackedObject.STATUS_NO_TARGET)
            self.assertEqual(r.debug_published, 0, "debug image made without a subscriber")
        # Raw frames decode to the same pixels as the compressed ones: a sane track (measured
        # 0.72 on these 12 frames, as from the compressed bag).
        self.assertGreater(util.mean_iou(results, frames[:12], truth), 0.5)

        received = dict((t, []) for t in DEBUG_TOPICS)
        lock = threading.Lock()

        def keep(topic):
            def cb(msg):
                with lock:
                    received[topic].append(msg)
            return cb

        subs = [rospy.Subscriber(t, Image, keep(t), queue_size=100) for t in DEBUG_TOPICS]
        polygons = []
        subs.append(rospy.Subscriber("/sht_tracker/polygon", PolygonStamped, polygons.append,
                                     queue_size=100))
        deadline = time.time() + 30.0
        while time.time() < deadline and not all(s.get_num_connections() > 0 for s in subs):
            time.sleep(0.05)
        self.assertTrue(all(s.get_num_connections() > 0 for s in subs))
        answers = self.play(player, frames, 12, 24, track_id)
        time.sleep(1.0)  # let the last images arrive
        for a in answers:
            self.assertEqual(a.debug_published, ALL_BITS)
        # The polygon of each frame is the tracked quadrilateral of its answer.
        by_stamp = dict((a.header.stamp, a) for a in answers)
        self.assertEqual(set(p.header.stamp for p in polygons), set(by_stamp))
        for p in polygons:
            corners = by_stamp[p.header.stamp].corners
            self.assertEqual(len(p.polygon.points), 4)
            for q, c in zip(p.polygon.points, corners):
                self.assertAlmostEqual(q.x, c.x, places=3)
                self.assertAlmostEqual(q.y, c.y, places=3)
        stamps = set(f.header.stamp for f in frames[12:24])
        for topic, (encoding, _) in DEBUG_TOPICS.items():
            with lock:
                got = list(received[topic])
            self.assertEqual(set(m.header.stamp for m in got), stamps, topic)
            for m in got:
                self.assertEqual(m.encoding, encoding, topic)
                self.assertGreater(m.width * m.height, 0, topic)
                self.assertEqual(len(m.data), m.step * m.height, topic)
                if topic != "/sht_tracker/debug/superpixels":
                    self.assertEqual((m.width, m.height), (720, 400), topic)

        for s in subs:
            s.unregister()
        self.assertTrue(util.wait_until_unsubscribed(set(DEBUG_TOPICS)))
        time.sleep(1.0)  # and the nodelet's side of the links closes
        answers = self.play(player, frames, 24, 36, track_id)
        for a in answers:
            self.assertEqual(a.debug_published, 0, "debug image made after unsubscribing")
            self.assertEqual(a.error, "")


if __name__ == "__main__":
    rospy.init_node("test_debug_topics")
    rostest.rosrun("sht_tracker", "debug_topics", DebugTopicsTest, sys.argv)
