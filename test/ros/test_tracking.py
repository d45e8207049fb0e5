#!/usr/bin/python3
"""rostest: the bundled bag through tracker.launch, initialised on the init topic.

Asserts the mean IoU of the published boxes against the ground truth (floor ~miou_floor, from
measurement, see tracking.test), that the nodelet reproduces the sequence runner sht_track on
the same frames within ~runner_tolerance mean IoU, that every frame is answered in order with
nothing dropped or rejected, and reports the end-to-end latency (frame published -> track
received) and the nodelet's time per frame.
"""
import re
import subprocess
import sys
import unittest

import roslib.packages
import rospy
import rostest

import ros_test_utils as util
from ros_test_utils import bag_player
from sht_tracker.msg import TrackedObject


class TrackingTest(unittest.TestCase):
    def test_bag_is_tracked_like_the_sequence_runner(self):
        frames, truth = util.load_bundled_bag()
        player = bag_player.FramePlayer(rospy.get_param("~mode", "compressed"))
        self.assertTrue(player.wait_for_tracker(60.0), "the tracker did not connect")
        results = bag_player.play_sequence(player, frames, truth, init_frame=0, wait=True,
                                           timeout=120.0)

        self.assertEqual(len(results), len(frames))
        self.assertTrue(all(r is not None for r in results))
        self.assertTrue(results[0].init_frame)
        for r, f in zip(results, frames):
            self.assertEqual(r.header.stamp, f.header.stamp)
            self.assertEqual(r.header.frame_id, "camera")
            self.assertEqual(r.track_id, results[0].track_id)
            self.assertEqual(r.error, "")
            self.assertNotEqual(r.status, TrackedObject.STATUS_NO_TARGET)
        # Frame 0 reports the init box itself (the ground truth, 0-based).
        gt0 = truth[frames[0].header.stamp]
        for got, want in zip(util.track_box(results[0]), gt0):
            self.assertAlmostEqual(got, want, places=6)
        self.assertEqual(results[-1].frames_dropped, 0)
        self.assertEqual(results[-1].frames_rejected, 0)

        miou = util.mean_iou(results, frames, truth)
        floor = float(rospy.get_param("~miou_floor"))
        print("nodelet mean IoU %.4f (floor %.4f)" % (miou, floor))
        print("nodelet timing: " + bag_player.summary_line(results, player))
        self.assertGreaterEqual(miou, floor)

        # The sequence runner on the same frames (the bag holds the sequence's JPEG bytes).
        # ~runner: sht_track built on the core the nodelet links (tracking.test).
        name = rospy.get_param("~runner", "sht_track")
        runner = roslib.packages.find_node("sht_tracker", name)
        self.assertTrue(runner, name + " not found")
        out = subprocess.run([runner[0], "--sequence", rospy.get_param("~sequence"), "--output",
                              "/dev/null", "--quiet"], check=True, stdout=subprocess.PIPE,
                             universal_newlines=True).stdout
        runner_miou = float(re.search(r"miou=([0-9.]+)", out).group(1))
        print("sequence runner mean IoU %.4f" % runner_miou)
        self.assertLessEqual(abs(miou - runner_miou), float(rospy.get_param("~runner_tolerance")))


if __name__ == "__main__":
    rospy.init_node("test_tracking")
    rostest.rosrun("sht_tracker", "tracking", TrackingTest, sys.argv)
