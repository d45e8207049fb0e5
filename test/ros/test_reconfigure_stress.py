#!/usr/bin/python3
"""rostest: a dynamic_reconfigure change before every frame while tracking.

Changes alternate between a live parameter (use_superpixel_matching: applies from the next
frame) and one that applies at the next init (template_size, 32 <-> 16); every 10 frames a
stamped re-init makes the pending template size take effect.

Phase 1, frame by frame (40 frames): each change is acknowledged (the returned config holds the
new value) before the frame is sent; each answer must show the parameter in force: superpixel
stage time 0 exactly when matching is off (and > 0 when on and a local search ran), and the
template size of the last init (box width / state scale).
Phase 2, free-running (frames at 30 Hz, or 30 / ~time_scale Hz, from a thread, 120 frames; a change per frame period
from the main thread, racing the frames): every frame sent is answered or counted in
frames_dropped, no frame is rejected, and the nodelet still tracks at the end. ~threads: the
tracker's threads the launch set (2 by default: the model updates then run on the nodelet's
learning thread, racing the changes).
"""
import sys
import threading
import time
import unittest

import dynamic_reconfigure.client
import rospy
import rostest

import ros_test_utils as util
from ros_test_utils import bag_player
from sht_tracker.msg import TrackedObject

LOCAL_SEARCH = (TrackedObject.SEARCH_LOCAL_ONLY, TrackedObject.SEARCH_LOCAL_AT_CANDIDATE,
                TrackedObject.SEARCH_LOCAL_AT_LAST)


def stage_ms(msg, name):
    return dict(zip(msg.stage_names, msg.stage_ms)).get(name, 0.0)


class ReconfigureStressTest(unittest.TestCase):
    def test_change_on_every_frame(self):
        scale = float(rospy.get_param("~time_scale", 1.0))
        timeout = 60.0 * scale
        frames, truth = util.load_bundled_bag()
        player = bag_player.FramePlayer("compressed")
        self.assertTrue(player.wait_for_tracker(60.0 * scale), "the tracker did not connect")
        client = dynamic_reconfigure.client.Client("/sht_tracker", timeout=60 * scale)
        config = client.update_configuration({"use_superpixel_matching": True,
                                              "template_size": 32})
        self.assertEqual(config["threads"], rospy.get_param("~threads", 1))  # the launch's
        superpixel, pending_template, template = True, 32, None
        superpixel_at_init = None  # the core builds the superpixel model at init only if on
        on_but_no_model = 0
        track_id = 0
        changes = 0
        checked_on = checked_off = 0

        # ---- phase 1: frame by frame, the parameter in force checked on every answer ----
        t0 = time.time()
        for k in range(40):
            stamp = frames[k].header.stamp
            if k % 2 == 0:
                superpixel = not superpixel
                config = client.update_configuration({"use_superpixel_matching": superpixel})
                self.assertEqual(config["use_superpixel_matching"], superpixel)
            else:
                pending_template = 48 - pending_template  # 32 <-> 16
                config = client.update_configuration({"template_size": pending_template})
                self.assertEqual(config["template_size"], pending_template)
            changes += 1
            init = k % 10 == 0
            if init:
                player.send_init(truth[stamp], stamp)
            player.publish(frames[k])
            if init:
                msg = player.wait_answer(stamp, track_id + 1, timeout, lambda m: m.init_frame)
                self.assertIsNotNone(msg, "frame %d: no answer to the re-init" % k)
                track_id, template = msg.track_id, pending_template
                superpixel_at_init = superpixel
            else:
                msg = player.wait_answer(stamp, track_id, timeout)
                self.assertIsNotNone(msg, "frame %d: no answer" % k)
                self.assertFalse(msg.init_frame)
            self.assertEqual(msg.error, "", "frame %d" % k)
            self.assertNotEqual(msg.status, TrackedObject.STATUS_NO_TARGET, "frame %d" % k)
            # the template size of the last init is in force, whatever is pending
            self.assertAlmostEqual(msg.box.width / msg.state.scale, template, places=6)
            if not init:
                sp = stage_ms(msg, "superpixel")
                if not superpixel:
                    self.assertEqual(sp, 0.0, "frame %d: superpixel matching ran while off" % k)
                    checked_off += 1
                elif not superpixel_at_init:
                    # Switched on after an init made with it off: the core has no superpixel
                    # model until the next init (tracker.cpp builds it in init only), so the
                    # stage cannot run; counted, not checked (reported in RELIABILITY.md).
                    on_but_no_model += 1
                elif msg.search_case in LOCAL_SEARCH:
                    self.assertGreater(sp, 0.0, "frame %d: superpixel matching off while on" % k)
                    checked_on += 1
        phase1_s = time.time() - t0
        self.assertGreater(checked_on, 5)
        self.assertGreater(checked_off, 5)

        # ---- phase 2: free-running frames at 30 Hz, a change per frame period racing them ----
        NFRAMES = 120
        period = scale / 30.0  # 30 Hz; slower under ThreadSanitizer so the changes keep pace
        base = bag_player.shifted(frames, truth, 5000.0)[0]
        stream = [bag_player.restamped(base[(40 + k) % len(base)],
                                       base[0].header.stamp.to_sec() + 100.0 + k / 30.0)
                  for k in range(NFRAMES)]
        before = msg
        done = threading.Event()

        def publish():
            start = time.time()
            for k, m in enumerate(stream):
                time.sleep(max(0.0, start + k * period - time.time()))
                player.publish_image(m)
            done.set()

        t1 = time.time()
        thread = threading.Thread(target=publish)
        thread.start()
        k = 0
        t_changes = time.time()
        while not done.is_set():
            if k % 2 == 0:
                superpixel = not superpixel
                config = client.update_configuration({"use_superpixel_matching": superpixel})
                self.assertEqual(config["use_superpixel_matching"], superpixel)
            else:
                pending_template = 48 - pending_template
                config = client.update_configuration({"template_size": pending_template})
                self.assertEqual(config["template_size"], pending_template)
            changes += 1
            k += 1
            # one change per frame period, the round trip included (a loaded machine takes
            # 30-70 ms for one)
            time.sleep(max(0.0, t_changes + k * period - time.time()))
        thread.join()
        last = player.wait_answer(stream[-1].header.stamp, track_id, timeout)
        self.assertIsNotNone(last, "the last frame of phase 2 was not answered")
        phase2_s = time.time() - t1
        time.sleep(0.5)
        answered = [player.answer(m.header.stamp) for m in stream]
        answered = [a for a in answered if a is not None]
        received = last.frames_received - before.frames_received
        processed = last.frames_processed - before.frames_processed
        dropped = last.frames_dropped - before.frames_dropped
        rejected = last.frames_rejected - before.frames_rejected
        errors = [a.error for a in answered if a.error]
        print("reconfigure stress: %d changes (%d in phase 1 over %.1f s, frame by frame: "
              "superpixel in force checked on %d frames on / %d off, %d on without a model; "
              "%d in phase 2 over %.1f s); "
              "phase 2: sent %d, received %d, answered %d, dropped %d, rejected %d; last status %d"
              % (changes, 40, phase1_s, checked_on, checked_off, on_but_no_model, k, phase2_s, NFRAMES, received,
                 len(answered), dropped, rejected, last.status))
        if scale == 1.0:
            self.assertEqual(received, NFRAMES)
        else:
            # Under ThreadSanitizer the manager's callback threads can fall behind far enough
            # for roscpp's subscriber queue (5 messages) to drop a frame before the nodelet sees
            # it: such a frame is not received, so it cannot be counted.
            self.assertLessEqual(received, NFRAMES)
        self.assertEqual(processed + dropped, received)   # answered or counted as dropped
        self.assertEqual(len(answered), processed)
        self.assertEqual(rejected, 0)
        self.assertEqual(errors, [])
        self.assertNotEqual(last.status, TrackedObject.STATUS_NO_TARGET)
        self.assertAlmostEqual(last.box.width / last.state.scale, template, places=6)
        # The changes really raced the frames: at least one per 4 frames (measured 56-108 changes
        # over the 120 frames; fewer when a round trip takes longer than a frame period).
        self.assertGreaterEqual(k, NFRAMES // 4)


if __name__ == "__main__":
    rospy.init_node("test_reconfigure_stress")
    rostest.rosrun("sht_tracker", "reconfigure_stress", ReconfigureStressTest, sys.argv)
