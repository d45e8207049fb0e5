#!/usr/bin/python3
"""rostest: dynamic_reconfigure mid-run, re-initialisation mid-run (stamped on a past frame,
with catch-up; and by RegionOfInterest), and the ~stop service."""
import sys
import time
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
from sensor_msgs.msg import RegionOfInterest
from std_srvs.srv import Empty

import ros_test_utils as util
from ros_test_utils import bag_player
from sht_tracker.msg import TrackedObject


def stage_ms(msg, name):
    return dict(zip(msg.stage_names, msg.stage_ms)).get(name, 0.0)


class ReconfigureReinitTest(unittest.TestCase):
    def answer(self, player, frames, i, track_id, predicate=None):
        msg = player.wait_answer(frames[i].header.stamp, track_id, 120.0, predicate)
        self.assertIsNotNone(msg, "no answer for frame %d" % i)
        return msg

    def play(self, player, frames, first, last, track_id):
        out = []
        for i in range(first, last):
            player.publish(frames[i])
            out.append(self.answer(player, frames, i, track_id))
        return out

    def test_reconfigure_reinit_and_stop(self):
        frames, truth = util.load_bundled_bag(40)
        player = bag_player.FramePlayer("compressed")
        self.assertTrue(player.wait_for_tracker(60.0), "the tracker did not connect")
        client = dynamic_reconfigure.client.Client("/sht_tracker", timeout=60)
        results = bag_player.play_sequence(player, frames[:10], truth, init_frame=0)
        first_id = results[0].track_id
        self.assertGreaterEqual(first_id, 1)
        # The default set runs superpixel matching whenever the local search runs.
        self.assertTrue(any(stage_ms(r, "superpixel") > 0 for r in results[1:]))
        for r in results:
            self.assertAlmostEqual(r.box.width / r.state.scale, 32.0, places=6)

        # ---- a live change: switches a stage off from the next frame on ----
        config = client.update_configuration({"use_superpixel_matching": False,
                                              "num_particles": 300})
        self.assertFalse(config["use_superpixel_matching"])
        self.assertEqual(config["num_particles"], 300)
        live = self.play(player, frames, 10, 14, first_id)
        for r in live:
            self.assertEqual(r.error, "")
            self.assertEqual(stage_ms(r, "superpixel"), 0.0)
            self.assertNotEqual(r.status, TrackedObject.STATUS_NO_TARGET)

        # ---- an invalid set is refused and the values in force are reported back ----
        config = client.update_configuration({"tau_low": 0.9})  # needs tau_low < tau_weight
        self.assertAlmostEqual(config["tau_low"], 0.165)
        self.play(player, frames, 14, 15, first_id)

        # ---- a value that needs a re-init waits for it ----
        config = client.update_configuration({"template_size": 16, "use_superpixel_matching": True})
        self.assertEqual(config["template_size"], 16)
        for r in self.play(player, frames, 15, 20, first_id):
            self.assertAlmostEqual(r.box.width / r.state.scale, 32.0, places=6)
            self.assertEqual(r.track_id, first_id)

        # ---- re-init stamped on a past frame: applied to that frame, then catch-up ----
        self.play(player, frames, 20, 24, first_id)
        player.send_init(truth[frames[21].header.stamp], frames[21].header.stamp)
        r21 = self.answer(player, frames, 21, first_id + 1, lambda m: m.init_frame)
        self.assertEqual(r21.track_id, first_id + 1)
        for got, want in zip(util.track_box(r21), truth[frames[21].header.stamp]):
            self.assertAlmostEqual(got, want, places=4)
        self.assertAlmostEqual(r21.box.width / r21.state.scale, 16.0, places=6)  # applied now
        for i in (22, 23):  # the frames after it were tracked again for the new target
            r = self.answer(player, frames, i, first_id + 1)
            self.assertFalse(r.init_frame)
            self.assertEqual(r.error, "")
            self.assertAlmostEqual(r.box.width / r.state.scale, 16.0, places=6)
        self.play(player, frames, 24, 27, first_id + 1)

        # ---- re-init by RegionOfInterest: applied to the next frame ----
        roi_pub = rospy.Publisher("/sht_tracker/init_roi", RegionOfInterest, queue_size=1)
        deadline = time.time() + 30.0
        while roi_pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.05)
        x, y, w, h = truth[frames[27].header.stamp]
        roi = RegionOfInterest(x_offset=int(round(x)), y_offset=int(round(y)),
                               width=int(round(w)), height=int(round(h)))
        roi_pub.publish(roi)
        time.sleep(0.5)  # the init should arrive before the frame (separate connections) ...
        for i in (27, 28, 29):  # ... but on a loaded machine it may be a frame late
            player.publish(frames[i])
            r = self.answer(player, frames, i, first_id + 1)
            if r.init_frame:
                break
        self.assertTrue(r.init_frame, "the region of interest was never applied")
        self.assertEqual(r.track_id, first_id + 2)
        self.assertEqual((r.box.x, r.box.y, r.box.width, r.box.height),
                         (roi.x_offset, roi.y_offset, roi.width, roi.height))
        self.play(player, frames, i + 1, 30, first_id + 2)

        # ---- ~stop: no target until the next init ----
        rospy.wait_for_service("/sht_tracker/stop", 30.0)
        rospy.ServiceProxy("/sht_tracker/stop", Empty)()
        for r in self.play(player, frames, 30, 33, first_id + 2):
            self.assertEqual(r.status, TrackedObject.STATUS_NO_TARGET)
            self.assertEqual(r.search_case, TrackedObject.SEARCH_NONE)
            self.assertEqual(r.track_id, first_id + 2)
            self.assertEqual(r.box.width, 0.0)
        player.send_init(truth[frames[34].header.stamp], frames[34].header.stamp)
        time.sleep(0.5)
        player.publish(frames[34])
        self.answer(player, frames, 34, first_id + 3, lambda m: m.init_frame)
        for r in self.play(player, frames, 35, 40, first_id + 3):
            self.assertNotEqual(r.status, TrackedObject.STATUS_NO_TARGET)
            self.assertEqual(r.frames_rejected, 0)


if __name__ == "__main__":
    rospy.init_node("test_reconfigure_reinit")
    rostest.rosrun("sht_tracker", "reconfigure_reinit", ReconfigureReinitTest, sys.argv)
