#!/usr/bin/python3
"""rostest: bad input never takes the tracker down, and each case is reported as the
TrackedObject documents it; frames that arrive faster than they are tracked are dropped and
counted, not queued.

/sht_tracker   the standalone node sht_tracker_node, raw sensor_msgs/Image on /camera/image_raw
/sht_tracker_c the nodelet loaded by tracker_nodelet.launch into a separate manager, on
               /camera_c/image_raw/compressed
"""
import sys
import time
import unittest

import cv2
import rospy
import rostest
from geometry_msgs.msg import Point32, PolygonStamped
from sensor_msgs.msg import CompressedImage, Image

import ros_test_utils as util
from ros_test_utils import bag_player
from sht_tracker.msg import TrackedObject

NO_TARGET = TrackedObject.STATUS_NO_TARGET


restamped = bag_player.restamped


class BadInputTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.frames, cls.truth = util.load_bundled_bag(20)
        cls.player = bag_player.FramePlayer("raw", "/camera/image_raw", "/sht_tracker/init",
                                            "/sht_tracker/track")
        assert cls.player.wait_for_tracker(60.0), "the node did not connect"
        cls.images = [bag_player.to_image_msg(bag_player.decode(f), f.header) for f in cls.frames]
        cls.clock = 2000000000.0  # stamps of the probes, one apart

    def replay(self, player, count):
        """The first `count` bag frames restamped after every earlier stamp (a replay must not
        meet its earlier stamps in the tracker's frame buffer), with their ground truth."""
        BadInputTest.clock += 1000.0
        offset = BadInputTest.clock - self.frames[0].header.stamp.to_sec()
        return bag_player.shifted(self.frames[:count], self.truth, offset)

    def probe(self, image, track_id=0):
        """Publishes one Image (restamped) and returns the node's answer."""
        BadInputTest.clock += 1.0
        msg = restamped(image, BadInputTest.clock)
        self.player.publish_image(msg)
        answer = self.player.wait_answer(msg.header.stamp, track_id, 120.0)
        self.assertIsNotNone(answer, "no answer: the node is down or stuck")
        return answer

    def start_tracking(self):
        frames, truth = self.replay(self.player, 3)
        results = bag_player.play_sequence(self.player, frames, truth, 0)
        self.assertNotEqual(results[-1].status, NO_TARGET)
        return results[-1]

    def send_init(self, points, stamp=rospy.Time()):
        msg = PolygonStamped()
        msg.header.stamp = stamp
        msg.polygon.points = [Point32(x, y, 0.0) for x, y in points]
        self.player.init_pub.publish(msg)
        time.sleep(0.5)  # the init travels on its own connection: let it arrive first

    def probe_until(self, image, track_id, done, tries=4):
        """Probes until done(answer): an unstamped init applies to the next frame *after it
        arrives*, which on a loaded machine may be one probe later than sent."""
        for _ in range(tries):
            answer = self.probe(image, track_id)
            if done(answer):
                return answer
        self.fail("the init was not applied within %d frames" % tries)

    def test_1_bad_images_are_rejected_and_tracking_goes_on(self):
        last = self.start_tracking()
        tid, rejected = last.track_id, last.frames_rejected
        good = self.images[3]

        float_image = Image(header=good.header, height=good.height, width=good.width,
                            encoding="32FC1", step=good.width * 4,
                            data=bytes(good.width * good.height * 4))
        empty = Image(header=good.header, encoding="bgr8")
        short = Image(header=good.header, height=good.height, width=good.width, encoding="bgr8",
                      step=good.step, data=good.data[:len(good.data) // 2])
        cases = [(float_image, "'32FC1' is not supported"), (empty, "empty image"),
                 (short, "bytes, step x height needs")]
        for image, reason in cases:
            answer = self.probe(image, tid)
            self.assertIn(reason, answer.error)
            self.assertNotEqual(answer.status, NO_TARGET)  # the last estimate stays
            self.assertEqual(answer.track_id, tid)
            self.assertGreater(answer.box.width, 0.0)
            rejected += 1
            self.assertEqual(answer.frames_rejected, rejected)
        answer = self.probe(good, tid)
        self.assertEqual(answer.error, "")
        self.assertNotEqual(answer.status, NO_TARGET)
        self.assertNotEqual(answer.search_case, TrackedObject.SEARCH_NONE)

    def test_2_bad_inits_are_rejected_and_tracking_goes_on(self):
        last = self.start_tracking()
        tid = last.track_id
        cases = [([(5000, 5000), (5100, 5100)], "less than half inside"),  # outside the image
                 ([(0, 0), (1e12, 1e12)], "init box (0, 0, 1e+12, 1e+12) lies less than half"),
                 ([(100, 100), (100, 140)], "0x40 is smaller than the minimum 2x2"),
                 ([(100, 100), (100, 100)], "0x0 is smaller than the minimum 2x2"),
                 ([(0, 0), (0, 10), (10, 10), (10, 0)], "degenerate or mirrored"),
                 ([(1, 1), (5, 5), (9, 1)], "has 3 points")]
        for points, reason in cases:
            self.send_init(points)
            answer = self.probe_until(self.images[4], tid, lambda a: a.init_error != "")
            self.assertIn(reason, answer.init_error)
            self.assertEqual(answer.error, "")
            self.assertFalse(answer.init_frame)
            self.assertEqual(answer.track_id, tid)  # still the old target
            self.assertNotEqual(answer.status, NO_TARGET)
            # reported once: the next frame is clean
            self.assertEqual(self.probe(self.images[4], tid).init_error, "")

    def test_3_a_frame_of_a_new_size_stops_tracking_until_the_next_init(self):
        last = self.start_tracking()
        tid = last.track_id
        half = cv2.resize(bag_player.decode(self.frames[3]), (360, 200),
                          interpolation=cv2.INTER_AREA)
        small = bag_player.to_image_msg(half, self.frames[3].header)
        answer = self.probe(small, tid)
        self.assertIn("image size changed from 720x400 to 360x200", answer.error)
        self.assertEqual(answer.status, NO_TARGET)
        answer = self.probe(small, tid)
        self.assertEqual(answer.status, NO_TARGET)
        self.assertEqual(answer.error, "")
        # A new init on the new size starts again.
        x, y, w, h = self.truth[self.frames[3].header.stamp]
        self.send_init([(x / 2, y / 2), ((x + w) / 2, (y + h) / 2)])
        answer = self.probe_until(small, tid, lambda a: a.init_frame)
        self.assertEqual(answer.track_id, tid + 1)
        answer = self.probe(small, tid + 1)
        self.assertNotEqual(answer.status, NO_TARGET)

    def test_4_undecodable_compressed_frames_are_rejected(self):
        player = bag_player.FramePlayer("compressed", "/camera_c/image_raw",
                                        "/sht_tracker_c/init", "/sht_tracker_c/track")
        self.assertTrue(player.wait_for_tracker(60.0))
        frames, truth = self.replay(player, 4)
        results = bag_player.play_sequence(player, frames[:3], truth, 0)
        tid = results[-1].track_id
        cases = [(b"", "empty compressed image"), (b"\x01\x02\x03 not a jpeg",
                                                   "could not be decoded")]
        for i, (data, reason) in enumerate(cases):
            msg = CompressedImage(format="jpeg", data=data)
            BadInputTest.clock += 1.0
            msg.header.stamp = rospy.Time.from_sec(BadInputTest.clock)
            player.publish_image(msg)
            answer = player.wait_answer(msg.header.stamp, tid, 120.0)
            self.assertIsNotNone(answer)
            self.assertIn(reason, answer.error)
            self.assertNotEqual(answer.status, NO_TARGET)
        player.publish(frames[3])
        answer = player.wait_answer(frames[3].header.stamp, tid, 120.0)
        self.assertEqual(answer.error, "")
        self.assertNotEqual(answer.status, NO_TARGET)

    def test_5_frames_arriving_while_busy_are_dropped_and_counted(self):
        player = bag_player.FramePlayer("compressed", "/camera_c/image_raw",
                                        "/sht_tracker_c/init", "/sht_tracker_c/track")
        self.assertTrue(player.wait_for_tracker(60.0))
        frames, truth = self.replay(player, 3)
        results = bag_player.play_sequence(player, frames, truth, 0)
        before = results[-1]
        # 40 frames in about 80 ms: far faster than one is tracked.
        BadInputTest.clock += 1000.0
        burst = [restamped(self.frames[i % len(self.frames)], BadInputTest.clock + 0.01 * i)
                 for i in range(40)]
        for msg in burst:
            player.publish_image(msg)
            time.sleep(0.002)
        last = player.wait_answer(burst[-1].header.stamp, before.track_id, 120.0)
        self.assertIsNotNone(last, "the newest frame of a burst must be tracked")
        time.sleep(1.0)
        answered = [m for m in (player.answer(b.header.stamp) for b in burst) if m is not None]
        received = last.frames_received - before.frames_received
        processed = last.frames_processed - before.frames_processed
        dropped = last.frames_dropped - before.frames_dropped
        print("burst of 40: received %d, processed %d, dropped %d" % (received, processed,
                                                                     dropped))
        self.assertLessEqual(received, 40)
        self.assertEqual(processed + dropped, received)  # every frame is tracked or counted
        self.assertGreater(dropped, 0)
        self.assertEqual(len(answered), processed)
        # No queue: a tracked frame waited at most for the frame before it.
        longest = max(m.processing_ms for m in answered)
        for m in answered:
            self.assertLess(m.queue_ms, 2.0 * longest + 500.0)


if __name__ == "__main__":
    rospy.init_node("test_bad_input")
    rostest.rosrun("sht_tracker", "bad_input", BadInputTest, sys.argv)
