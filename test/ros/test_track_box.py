#!/usr/bin/python3
"""rostest: ~track_box carries the tracked box as opencv_apps/RotatedRectStamped (CamShift's
convention: cv::RotatedRect, angle in degrees) on every frame tracked with status TRACKING and on
no other; ~init_box starts tracking on the first frame, and a bad one is answered with an
init_error and not applied.

/sht_tracker            ~init_box = the bag's first ground-truth box, raw Image on /camera/image_raw
/sht_tracker_outside    ~init_box outside the image, on /camera_b/image_raw
/sht_tracker_malformed  ~init_box with 3 values, on /camera_c/image_raw
"""
import math
import sys
import threading
import time
import unittest

import cv2
import rospy
import rostest
from geometry_msgs.msg import Point32, PolygonStamped
from opencv_apps.msg import RotatedRectStamped

import ros_test_utils as util
from ros_test_utils import bag_player
from sht_tracker.msg import TrackedObject

TRACKING = TrackedObject.STATUS_TRACKING


class TrackBoxTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.frames, cls.truth = util.load_bundled_bag(40)
        cls.boxes = {}
        cls.lock = threading.Lock()
        cls.box_sub = rospy.Subscriber("/sht_tracker/track_box", RotatedRectStamped, cls.keep,
                                       queue_size=100)
        cls.player = bag_player.FramePlayer("raw")
        assert cls.player.wait_for_tracker(60.0), "the node did not connect"
        deadline = time.time() + 30.0
        while time.time() < deadline and cls.box_sub.get_num_connections() == 0:
            time.sleep(0.05)

    @classmethod
    def keep(cls, msg):
        with cls.lock:
            cls.boxes.setdefault(msg.header.stamp, []).append(msg)

    def boxes_of(self, stamp):
        with self.lock:
            return list(self.boxes.get(stamp, []))

    def play(self, first, last, track_id):
        answers = []
        for i in range(first, last):
            self.player.publish(self.frames[i])
            msg = self.player.wait_answer(self.frames[i].header.stamp, track_id, 120.0)
            self.assertIsNotNone(msg, "no answer for frame %d" % i)
            answers.append(msg)
        time.sleep(0.5)  # the last boxes travel on their own connection
        return answers

    def check_box(self, box, answer):
        rect = box.rect
        self.assertEqual(box.header.frame_id, answer.header.frame_id)
        self.assertAlmostEqual(rect.center.x, answer.state.cx, places=6)
        self.assertAlmostEqual(rect.center.y, answer.state.cy, places=6)
        self.assertAlmostEqual(rect.size.width, answer.box.width, places=6)
        self.assertAlmostEqual(rect.size.height, answer.box.height, places=6)
        degrees = math.degrees(math.remainder(answer.state.rotation, 2.0 * math.pi))
        self.assertAlmostEqual(rect.angle, degrees, places=6)
        self.assertGreater(rect.angle, -180.0)
        self.assertLessEqual(rect.angle, 180.0)

    def test_1_init_box_and_track_box_on_tracked_frames(self):
        # The node started on the first frame from ~init_box, no ~init message sent.
        answers = self.play(0, 30, 1)
        first = answers[0]
        self.assertTrue(first.init_frame)
        self.assertEqual(first.track_id, 1)
        self.assertEqual(first.init_error, "")
        self.assertEqual((first.box.x, first.box.y, first.box.width, first.box.height),
                         (81.0, 217.0, 69.0, 73.0))
        self.assertGreater(util.mean_iou(answers, self.frames[:30], self.truth), 0.5)
        tracked = 0
        for a in answers:
            boxes = self.boxes_of(a.header.stamp)
            if a.status == TRACKING:
                self.assertEqual(len(boxes), 1, "one box per tracked frame")
                self.check_box(boxes[0], a)
                tracked += 1
            else:
                self.assertEqual(boxes, [], "a box on a frame reported %d" % a.status)
        print("track_box on %d of %d frames (the others not reported tracking)" %
              (tracked, len(answers)))
        self.assertGreater(tracked, 0)

    def test_2_rotated_init_gives_the_angle_in_degrees(self):
        # A rectangle rotated 20 degrees clockwise on the image, centred on the bird.
        cx, cy, w, h, angle = 115.0, 253.0, 60.0, 70.0, 20.0
        rect = ((cx, cy), (w, h), angle)
        pts = cv2.boxPoints(rect)  # BL, TL, TR, BR for OpenCV's convention
        corners = [pts[1], pts[2], pts[3], pts[0]]  # TL, TR, BR, BL as ~init takes them
        msg = PolygonStamped()
        msg.polygon.points = [Point32(float(x), float(y), 0.0) for x, y in corners]
        self.player.init_pub.publish(msg)
        time.sleep(0.5)
        frame = bag_player.restamped(self.frames[30], self.frames[39].header.stamp.to_sec() + 1.0)
        self.player.publish(frame)
        answer = self.player.wait_answer(frame.header.stamp, 2, 120.0, lambda m: m.init_frame)
        self.assertIsNotNone(answer, "the rotated init was not applied")
        time.sleep(0.5)
        boxes = self.boxes_of(frame.header.stamp)
        self.assertEqual(len(boxes), 1)
        got = boxes[0].rect
        self.assertAlmostEqual(got.angle, angle, places=3)
        self.assertAlmostEqual(got.center.x, cx, places=3)
        self.assertAlmostEqual(got.center.y, cy, places=3)
        self.assertAlmostEqual(got.size.width, w, places=3)
        self.assertAlmostEqual(got.size.height, h, places=3)
        # And OpenCV draws it where the tracker's corners are.
        back = cv2.boxPoints(((got.center.x, got.center.y), (got.size.width, got.size.height),
                              got.angle))
        for (x, y), c in zip([back[1], back[2], back[3], back[0]], answer.corners):
            self.assertAlmostEqual(x, c.x, places=2)
            self.assertAlmostEqual(y, c.y, places=2)

    def first_answer(self, image_topic, node):
        player = bag_player.FramePlayer("raw", image_topic, "/%s/init" % node,
                                        "/%s/track" % node)
        self.assertTrue(player.wait_for_tracker(60.0))
        player.publish(self.frames[0])
        answer = player.wait_answer(self.frames[0].header.stamp, 0, 120.0)
        self.assertIsNotNone(answer)
        player.publish(self.frames[1])
        second = player.wait_answer(self.frames[1].header.stamp, 0, 120.0)
        self.assertIsNotNone(second)
        return answer, second

    def test_3_bad_init_box_is_answered_and_not_applied(self):
        cases = [("/camera_b/image_raw", "sht_tracker_outside",
                  "init box (5000, 5000, 40, 40) lies less than half inside the 720x400 image"),
                 ("/camera_c/image_raw", "sht_tracker_malformed",
                  "~init_box has 3 values; expected [x, y, w, h]")]
        for topic, node, reason in cases:
            answer, second = self.first_answer(topic, node)
            self.assertEqual(answer.init_error, reason, node)
            self.assertFalse(answer.init_frame)
            self.assertEqual(answer.track_id, 0)
            self.assertEqual(answer.status, TrackedObject.STATUS_NO_TARGET)
            self.assertEqual(second.init_error, "")  # said once
            self.assertEqual(second.status, TrackedObject.STATUS_NO_TARGET)


if __name__ == "__main__":
    rospy.init_node("test_track_box")
    rostest.rosrun("sht_tracker", "track_box", TrackBoxTest, sys.argv)
