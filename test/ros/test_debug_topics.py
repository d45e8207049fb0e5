#!/usr/bin/python3
"""rostest: raw sensor_msgs/Image input, and the debug images computed and published only
while subscribed (TrackedObject.debug_published says which ones were made for each frame), at
the frame's size and with the content the README describes: the saliency map with the
candidates, the estimate and the chosen candidate marked; the superpixels of the search region
coloured over the dimmed frame."""
import sys
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
from geometry_msgs.msg import PolygonStamped
from sensor_msgs.msg import Image

import ros_test_utils as util
from ros_test_utils import bag_player
from sht_tracker.msg import TrackedObject

DEBUG_TOPICS = {
    "/sht_tracker/debug/overlay": ("bgr8", TrackedObject.DEBUG_OVERLAY),
    "/sht_tracker/debug/saliency": ("bgr8", TrackedObject.DEBUG_SALIENCY),
    "/sht_tracker/debug/superpixels": ("bgr8", TrackedObject.DEBUG_SUPERPIXELS),
}
ALL_BITS = (TrackedObject.DEBUG_OVERLAY | TrackedObject.DEBUG_SALIENCY |
            TrackedObject.DEBUG_SUPERPIXELS)
GREEN, YELLOW, MAGENTA = (0, 255, 0), (0, 255, 255), (255, 0, 255)  # BGR


def pixels(msg):
    return np.frombuffer(msg.data, np.uint8).reshape(msg.height, msg.step)[:, :msg.width * 3] \
        .reshape(msg.height, msg.width, 3)


def count(image, bgr):
    return int(np.count_nonzero(np.all(image == np.array(bgr, np.uint8), axis=2)))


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
                self.assertEqual((m.width, m.height), (720, 400), topic)
        self.check_saliency(received["/sht_tracker/debug/saliency"], by_stamp)
        self.check_superpixels(received["/sht_tracker/debug/superpixels"], by_stamp, frames)

        for s in subs:
            s.unregister()
        self.assertTrue(util.wait_until_unsubscribed(set(DEBUG_TOPICS)))
        time.sleep(1.0)  # and the nodelet's side of the links closes
        answers = self.play(player, frames, 24, 36, track_id)
        for a in answers:
            self.assertEqual(a.debug_published, 0, "debug image made after unsubscribing")
            self.assertEqual(a.error, "")


    def check_saliency(self, images, answers):
        chosen_seen = 0
        for m in images:
            a = answers[m.header.stamp]
            img = pixels(m)
            self.assertGreater(count(img, GREEN), 50, "the estimate is drawn")
            self.assertEqual(count(img, YELLOW) + count(img, MAGENTA) > 0, len(a.candidates) > 0)
            to_candidate = a.search_case in (TrackedObject.SEARCH_ACCEPT_CANDIDATE,
                                              TrackedObject.SEARCH_LOCAL_AT_CANDIDATE)
            # The chosen candidate (magenta) only when the search went to one.
            self.assertEqual(count(img, MAGENTA) > 0, to_candidate and len(a.candidates) > 0)
            chosen_seen += count(img, MAGENTA) > 0
        print("saliency images: %d, with a chosen candidate: %d" % (len(images), chosen_seen))

    def check_superpixels(self, images, answers, frames):
        originals = dict((f.header.stamp, bag_player.decode(f)) for f in frames)
        for m in images:
            a = answers[m.header.stamp]
            img = pixels(m).astype(np.int32)
            frame = originals[m.header.stamp].astype(np.int32)
            # Far from the target (bottom-right corner): the frame dimmed to 40 %.
            corner = np.abs(img[380:400, 690:720] - np.round(frame[380:400, 690:720] * 0.4))
            self.assertLessEqual(int(corner.max()), 1)
            # At the target: superpixel colours over it, not the dimmed frame.
            cx, cy = int(round(a.state.cx)), int(round(a.state.cy))
            inner = img[cy - 5:cy + 5, cx - 5:cx + 5]
            dimmed = np.round(frame[cy - 5:cy + 5, cx - 5:cx + 5] * 0.4)
            self.assertGreater(float(np.abs(inner - dimmed).mean()), 10.0)


if __name__ == "__main__":
    rospy.init_node("test_debug_topics")
    rostest.rosrun("sht_tracker", "debug_topics", DebugTopicsTest, sys.argv)
