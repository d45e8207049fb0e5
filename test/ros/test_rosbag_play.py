#!/usr/bin/python3
"""rostest: the bundled bag replayed by `rosbag play --clock` at 1x (launch/play_bag.launch,
/use_sim_time true), as a user replays, with nobody waiting for the tracker.

The bag starts paused; with ~send_init the test sends the first frame's ground-truth box on
/sht_tracker/init stamped with that frame's stamp, without it the tracker starts from its
~init_box (play_bag.launch init_box:=...); then it resumes playback (/player/pause_playback) and
collects ~track. Asserts: the first frame is the init frame with the init box; every frame is
answered but those that arrive while the init frame is processed (at most ~startup_drops) and at
most ~max_drop_share of the frames after them; frames_dropped counts exactly the frames not
answered; the mean IoU over the answered frames is at least ~miou_floor (measured, see
rosbag_play.test).
"""
import sys
import threading
import time
import unittest

import rosgraph
import rospy
import rostest
from geometry_msgs.msg import PolygonStamped
from std_srvs.srv import SetBool

import ros_test_utils as util
from ros_test_utils import bag_player
from sht_tracker.msg import TrackedObject


class RosbagPlayTest(unittest.TestCase):
    def setUp(self):
        self.cond = threading.Condition()
        self.answers = {}  # stamp -> newest TrackedObject
        self.last = None
        self.sub = rospy.Subscriber("/sht_tracker/track", TrackedObject, self.on_track,
                                    queue_size=1000, tcp_nodelay=True)
        self.init_pub = rospy.Publisher("/sht_tracker/init", PolygonStamped, queue_size=1,
                                        latch=True)

    def on_track(self, msg):
        with self.cond:
            self.answers[msg.header.stamp] = msg
            self.last = msg
            self.cond.notify_all()

    def wait_for_tracker(self, topic, timeout):
        """Until the tracker subscribes to the bag's image topic and to our init, and we to its
        track (wall clock: the bag's clock stands still while it is paused)."""
        master = rosgraph.Master(rospy.get_name())
        deadline = time.time() + timeout
        while time.time() < deadline:
            _, subs, _ = master.getSystemState()
            image_subscribed = any(name == topic and "/sht_tracker_manager" in nodes
                                   for name, nodes in subs)
            if (image_subscribed and self.init_pub.get_num_connections() > 0 and
                    self.sub.get_num_connections() > 0):
                return True
            time.sleep(0.1)
        return False

    def test_rosbag_play_at_1x(self):
        frames, truth = util.load_bundled_bag()
        stamps = [f.header.stamp for f in frames]
        self.assertTrue(self.wait_for_tracker("/camera/image_raw/compressed", 60.0),
                        "the tracker did not connect")
        if rospy.get_param("~send_init"):
            self.init_pub.publish(bag_player.box_polygon(truth[stamps[0]], stamps[0], "camera"))
            time.sleep(1.0)  # the latched init reaches the nodelet before the first frame
        rospy.wait_for_service("/player/pause_playback", 30.0)
        started = time.time()
        self.assertTrue(rospy.ServiceProxy("/player/pause_playback", SetBool)(False).success)

        # The bag lasts 9.8 s at 1x; then wait for the last answers.
        deadline = time.time() + 60.0
        with self.cond:
            while time.time() < deadline:
                if stamps[-1] in self.answers:
                    break
                self.cond.wait(0.2)
        time.sleep(0.5)  # a re-tracked last frame may be answered twice
        with self.cond:
            answers = dict(self.answers)
            last = self.last
        played = time.time() - started
        self.assertIsNotNone(last, "no track message at all")

        first = answers.get(stamps[0])
        self.assertIsNotNone(first, "the first frame was not answered")
        self.assertTrue(first.init_frame)
        for got, want in zip(util.track_box(first), truth[stamps[0]]):
            self.assertAlmostEqual(got, want, places=4)

        answered = [s for s in stamps if s in answers]
        lost = [a for a in answered if answers[a].status == TrackedObject.STATUS_NO_TARGET]
        ious = [util.iou(util.track_box(answers[s]), truth[s])
                for s in answered if s in truth]
        miou = sum(ious) / len(ious)
        dropped = last.frames_dropped
        floor = float(rospy.get_param("~miou_floor"))
        max_drop = float(rospy.get_param("~max_drop_share")) * len(frames)
        print("rosbag play 1x (%s): %d frames, %d answered, frames_received %d, frames_dropped %d, "
              "frames_rejected %d, mean IoU over answered %.4f (floor %.2f), %.1f s" %
              ("stamped init" if rospy.get_param("~send_init") else "~init_box",
               len(frames), len(answered), last.frames_received, dropped, last.frames_rejected,
               miou, floor, played))
        print("frames not answered (dropped): %s; node ms of the first answered: %s" % (
            [i for i, s in enumerate(stamps) if s not in answers],
            ["%d:%.0f" % (i, answers[s].processing_ms) for i, s in enumerate(stamps[:15])
             if s in answers]))
        self.assertEqual(lost, [], "frames answered without a target")
        self.assertEqual(last.frames_rejected, 0)
        # Every frame not answered is one the nodelet counted as dropped (none lost unnoticed).
        missing = [i for i, s in enumerate(stamps) if s not in answers]
        self.assertEqual(dropped, len(missing))
        # Frames arriving while the init frame is processed (measured 237 ms on a loaded 2-core
        # machine, up to ~1 s at load 10) are dropped but for the newest: at most ~startup_drops.
        # After that the tracker keeps up with 10 Hz: at most ~max_drop_share of the frames.
        resumed = next(i for i in range(1, len(stamps)) if stamps[i] in answers)
        startup = resumed - 1
        steady = [i for i in missing if i > resumed]
        print("start-up drops %d, later drops %d" % (startup, len(steady)))
        self.assertLessEqual(startup, int(rospy.get_param("~startup_drops")))
        self.assertLessEqual(len(steady), max_drop)
        self.assertGreaterEqual(miou, floor)


if __name__ == "__main__":
    rospy.init_node("test_rosbag_play")
    rostest.rosrun("sht_tracker", "rosbag_play", RosbagPlayTest, sys.argv)
