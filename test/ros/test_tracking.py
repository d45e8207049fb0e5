#!/usr/bin/python3
"""rostest: the bundled bag through tracker.launch, initialised on the init topic.

Asserts the mean IoU of the published boxes against the ground truth (floor ~miou_floor, from
measurement, see tracking.test), that the nodelet reproduces the sequence runner sht_track on
the same frames within ~runner_tolerance mean IoU (with ~exact_boxes, every box equal to the
runner's at its printed precision), that every frame is answered in order with nothing dropped
or rejected, and reports the end-to-end latency (frame published -> track received) and the
nodelet's time per frame. ~threads: the value the node must run with (checked on the parameter
server).
"""
import os
import re
import subprocess
import sys
import tempfile
import unittest

import roslib.packages
import rospy
import rostest

import ros_test_utils as util
from ros_test_utils import bag_player
from sht_tracker.msg import TrackedObject


class TrackingTest(unittest.TestCase):
    def test_bag_is_tracked_like_the_sequence_runner(self):
        threads = rospy.get_param("~threads", 1)
        self.assertEqual(rospy.get_param("/sht_tracker/threads", 1), threads)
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
        with tempfile.TemporaryDirectory() as tmp:
            boxes_path = os.path.join(tmp, "boxes.txt")
            out = subprocess.run([runner[0], "--sequence", rospy.get_param("~sequence"),
                                  "--output", boxes_path, "--quiet"], check=True,
                                 stdout=subprocess.PIPE, universal_newlines=True).stdout
            with open(boxes_path) as f:
                runner_boxes = [[float(v) for v in line.split(",")] for line in f if line.strip()]
        runner_miou = float(re.search(r"miou=([0-9.]+)", out).group(1))
        print("sequence runner mean IoU %.4f" % runner_miou)
        self.assertLessEqual(abs(miou - runner_miou), float(rospy.get_param("~runner_tolerance")))
        if rospy.get_param("~exact_boxes", False):
            # The runner writes 1-based boxes at two decimals: the nodelet's, so written, match.
            self.assertEqual(len(runner_boxes), len(results))
            for k, (r, want) in enumerate(zip(results, runner_boxes)):
                got = util.track_box(r)
                got = [got[0] + 1.0, got[1] + 1.0, got[2], got[3]]
                for g, w in zip(got, want):
                    self.assertAlmostEqual(g, w, delta=0.0051, msg="frame %d: %s against %s"
                                           % (k, got, want))


if __name__ == "__main__":
    rospy.init_node("test_tracking")
    rostest.rosrun("sht_tracker", "tracking", TrackingTest, sys.argv)
