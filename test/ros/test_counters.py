#!/usr/bin/python3
"""rostest: the counters add up after a stamped init re-tracks buffered frames
(frames_received = frames_processed + frames_dropped, the second answers in frames_retracked); a
bad stamped init says why on the next answer and re-tracks nothing; the stamped-init buffer is
bounded in bytes (~frame_buffer_bytes), what it drops counted in frames_evicted.

/sht_tracker    the standalone node, raw Image on /camera/image_raw, default buffer (10 frames)
/sht_tracker_b  the same on /camera_b/image_raw with ~frame_buffer_bytes 2600000: three raw
                720x400 bgr8 frames (864000 bytes each)
"""
import sys
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Point32, PolygonStamped

import ros_test_utils as util
from ros_test_utils import bag_player


def identity_holds(msg):
    return msg.frames_received == msg.frames_processed + msg.frames_dropped


class CountersTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.frames, cls.truth = util.load_bundled_bag(30)

    def player_for(self, image_topic, node):
        player = bag_player.FramePlayer("raw", image_topic, "/%s/init" % node, "/%s/track" % node)
        self.assertTrue(player.wait_for_tracker(60.0), node)
        return player

    def answers_count(self, player, frames):
        return sum(len(player.answers(f.header.stamp)) for f in frames)

    def test_1_stamped_init_retracks_and_the_counters_add_up(self):
        player = self.player_for("/camera/image_raw", "sht_tracker")
        frames = self.frames[:20]
        results = bag_player.play_sequence(player, frames, self.truth, 0)
        last = results[-1]
        self.assertTrue(identity_holds(last))
        self.assertEqual(last.frames_retracked, 0)
        # A stamped init on frame 12 (in the buffer of 10: frames 10..19): frames 12..19 are
        # tracked again with the new target.
        stamp = frames[12].header.stamp
        player.send_init(self.truth[stamp], stamp)
        newest = player.wait_answer(frames[19].header.stamp, last.track_id + 1, 120.0)
        self.assertIsNotNone(newest, "the catch-up did not reach the newest frame")
        time.sleep(0.5)
        retracked = [player.answers(f.header.stamp)[-1] for f in frames[12:20]]
        self.assertTrue(retracked[0].init_frame)
        for m in retracked:
            self.assertTrue(m.retracked)
            self.assertEqual(m.track_id, last.track_id + 1)
        print("after the catch-up: received %d, processed %d, dropped %d, retracked %d" %
              (newest.frames_received, newest.frames_processed, newest.frames_dropped,
               newest.frames_retracked))
        self.assertTrue(identity_holds(newest), "received %d != processed %d + dropped %d" %
                        (newest.frames_received, newest.frames_processed, newest.frames_dropped))
        self.assertEqual(newest.frames_processed, last.frames_processed)
        self.assertEqual(newest.frames_retracked, 8)
        # Every answer is counted once: first answers in processed, second ones in retracked.
        self.assertEqual(self.answers_count(player, frames),
                         newest.frames_processed + newest.frames_retracked)
        # The next frame is a first answer again.
        nxt = bag_player.restamped(self.frames[20], frames[19].header.stamp.to_sec() + 0.04)
        player.publish(nxt)
        answer = player.wait_answer(nxt.header.stamp, last.track_id + 1, 120.0)
        self.assertFalse(answer.retracked)
        self.assertEqual(answer.frames_processed, newest.frames_processed + 1)
        self.assertTrue(identity_holds(answer))

    def test_2_bad_stamped_init_says_why_on_the_next_answer(self):
        player = self.player_for("/camera/image_raw", "sht_tracker")
        frames, truth = bag_player.shifted(self.frames[:6], self.truth, 3000.0)
        results = bag_player.play_sequence(player, frames, truth, 0)
        before = results[-1]
        count = self.answers_count(player, frames)
        # Coordinates around 1e12, stamped with a buffered frame: the polygon decodes (a box of
        # 1e12 x 1e12), the core refuses it on that frame.
        msg = PolygonStamped()
        msg.header.stamp = frames[3].header.stamp
        msg.polygon.points = [Point32(0.0, 0.0, 0.0), Point32(1e12, 1e12, 0.0)]
        player.init_pub.publish(msg)
        time.sleep(1.0)
        nxt = bag_player.restamped(self.frames[6], frames[5].header.stamp.to_sec() + 0.04)
        player.publish(nxt)
        answer = player.wait_answer(nxt.header.stamp, 0, 120.0)
        self.assertIsNotNone(answer)
        self.assertEqual(answer.init_error,
                         "init box (0, 0, 1e+12, 1e+12) lies less than half inside the 720x400 "
                         "image")
        self.assertFalse(answer.init_frame)
        self.assertEqual(answer.track_id, before.track_id)  # the old target goes on
        self.assertEqual(answer.frames_retracked, before.frames_retracked)
        self.assertEqual(self.answers_count(player, frames), count, "frames re-tracked")
        self.assertTrue(identity_holds(answer))
        # Said once.
        nxt2 = bag_player.restamped(self.frames[7], nxt.header.stamp.to_sec() + 0.04)
        player.publish(nxt2)
        self.assertEqual(player.wait_answer(nxt2.header.stamp, 0, 120.0).init_error, "")

    def test_3_the_buffer_is_bounded_in_bytes(self):
        player = self.player_for("/camera_b/image_raw", "sht_tracker_b")
        frames = self.frames[:8]
        results = bag_player.play_sequence(player, frames, self.truth, 0)
        for i, m in enumerate(results):
            # 864000 bytes a frame, 2600000 kept: 3 frames; the 4th and later push one out each.
            self.assertEqual(m.frames_evicted, max(0, i - 2), "frame %d" % i)
        # A stamped init on frame 1, evicted: it starts on the oldest kept frame, 5.
        stamp = frames[1].header.stamp
        player.send_init(self.truth[stamp], stamp)
        answer = player.wait_answer(frames[5].header.stamp, results[-1].track_id + 1, 120.0,
                                    lambda m: m.init_frame)
        self.assertIsNotNone(answer, "the init did not start on the oldest kept frame")
        self.assertTrue(answer.retracked)
        newest = player.wait_answer(frames[7].header.stamp, results[-1].track_id + 1, 120.0)
        self.assertEqual(newest.frames_retracked, 3)
        self.assertTrue(identity_holds(newest))


if __name__ == "__main__":
    rospy.init_node("test_counters")
    rostest.rosrun("sht_tracker", "counters", CountersTest, sys.argv)
