#!/usr/bin/python3
"""rostest: the bundled bag (Bird2, recorded at 30 fps) played at 5x and 10x real time.

The bag (99 frames) is played forward, backward, forward, backward, forward (491 frames, so
the target moves continuously and no re-init is needed), each frame restamped, without waiting for answers. The
nodelet keeps one waiting slot: what it cannot track is dropped and counted. Checked per speed:
  - every frame received is either tracked (answered) or counted in frames_dropped;
  - frames were dropped (the run is faster than tracking) and the newest frame was tracked;
  - end-to-end latency (publishing a frame here to receiving its TrackedObject here) is bounded
    by the slot design: waiting for at most one frame in work, plus its own processing, plus a
    transport margin;
  - no queue growth: the mean latency of the last third of the answered frames is not above the
    first third's plus a margin;
  - the node is alive and tracking at the end: a last frame sent and waited for is answered with
    a target (status other than NO_TARGET, no error), and a re-init on the bag's first frame,
    played frame by frame, tracks (mean IoU floor). The IoU of the frames tracked during the
    fast run is printed, not checked: with 70-85 % of the frames dropped the bird moves 4-7 frames'
    worth between two tracked frames, and which frames are dropped depends on the machine's load.
"""
import sys
import time
import unittest

import rospy
import rostest

import ros_test_utils as util
from ros_test_utils import bag_player
from sht_tracker.msg import TrackedObject

FPS = 30.0
TRANSPORT_MARGIN_MS = 150.0  # ROS transport, JPEG decode, Python scheduling on a loaded machine
GROWTH_MARGIN_MS = 40.0      # last third vs first third
# Mean IoU of bag frames 2-8 tracked frame by frame after a re-init at the end of the fast run:
# measured 0.8168 at 6bb4542 (deterministic: the same frames from a fresh init); floor = -0.10,
# rounded down.
AFTER_IOU_FLOOR = 0.71


def mean(values):
    return sum(values) / len(values) if values else float("nan")


class FastPlaybackTest(unittest.TestCase):
    clock = 3000000000.0

    @classmethod
    def setUpClass(cls):
        cls.frames, cls.truth = util.load_bundled_bag()
        cls.player = bag_player.FramePlayer("compressed")
        assert cls.player.wait_for_tracker(60.0), "the tracker did not connect"

    def ping_pong(self, speed):
        """Forward and back twice more: frames restamped at the bag's 30 fps spacing, after every
        earlier stamp; truth by the new stamp."""
        n = len(self.frames)
        order = list(range(n))
        for _ in range(2):  # back and forth twice more
            order += list(range(n - 2, -1, -1)) + list(range(1, n))
        FastPlaybackTest.clock += 10000.0
        out, truth = [], {}
        for k, i in enumerate(order):
            msg = bag_player.restamped(self.frames[i], FastPlaybackTest.clock + k / FPS)
            out.append(msg)
            if self.frames[i].header.stamp in self.truth:
                truth[msg.header.stamp] = self.truth[self.frames[i].header.stamp]
        return out, truth

    def run_speed(self, speed):
        player = self.player
        frames, truth = self.ping_pong(speed)
        # Init on the first frame and wait for it, so the fast part starts while tracking.
        init = bag_player.play_sequence(player, frames[:1], truth, 0)[0]
        tid = init.track_id
        self.assertTrue(init.init_frame)
        sent = {}
        period = 1.0 / (FPS * speed)
        start = time.time()
        for k, msg in enumerate(frames[1:-1]):
            time.sleep(max(0.0, start + k * period - time.time()))
            sent[msg.header.stamp] = time.time()
            player.publish_image(msg)
        play_s = time.time() - start
        newest = frames[-2]
        last = player.wait_answer(newest.header.stamp, tid, 60.0)
        self.assertIsNotNone(last, "the newest frame of the fast run was not tracked")
        time.sleep(0.5)
        # Latency per answered frame, in publishing order.
        answered = []
        with player._cond:
            for msg in frames[1:-1]:
                got = player._answers.get(msg.header.stamp)
                if got:
                    answered.append((got[0][1], 1e3 * (got[0][0] - sent[msg.header.stamp])))
        received = last.frames_received - init.frames_received
        processed = last.frames_processed - init.frames_processed
        dropped = last.frames_dropped - init.frames_dropped
        lat = [l for _, l in answered]
        third = max(1, len(lat) // 3)
        first, final = mean(lat[:third]), mean(lat[-third:])
        proc = sorted(m.processing_ms for m, _ in answered)
        proc_max = proc[-1]
        bound = 2.0 * proc_max + TRANSPORT_MARGIN_MS
        # Alive: one more frame, waited for, answered with a target ...
        player.publish_image(frames[-1])
        end = player.wait_answer(frames[-1].header.stamp, tid, 60.0)
        self.assertIsNotNone(end, "no answer after the fast run: the node is down or stuck")
        end_iou = util.iou(util.track_box(end), truth.get(frames[-1].header.stamp))
        # ... and tracking: a re-init on the bag's first frames, played frame by frame.
        FastPlaybackTest.clock += 1000.0
        again, again_truth = bag_player.shifted(
            self.frames[:8], self.truth, FastPlaybackTest.clock - self.frames[0].header.stamp.to_sec())
        after = bag_player.play_sequence(player, again, again_truth, 0)
        after_iou = util.mean_iou(after[1:], again[1:], again_truth)
        ious = [util.iou(util.track_box(m), truth[m.header.stamp])
                for m, _ in answered if m.header.stamp in truth]
        print("speed %gx: sent %d frames in %.2f s (%.0f Hz); received %d, tracked %d, "
              "dropped %d (%.0f %%); latency mean %.1f ms, max %.1f ms (bound %.1f = 2 x max "
              "processing %.1f + %.0f); first third %.1f ms, last third %.1f ms; queue_ms max "
              "%.1f; mean IoU of tracked frames %.3f; final frame status %d IoU %.3f; after a re-init, "
              "mean IoU of 7 frames %.4f"
              % (speed, len(sent), play_s, len(sent) / play_s, received, processed, dropped,
                 100.0 * dropped / max(received, 1), mean(lat), max(lat), bound, proc_max,
                 TRANSPORT_MARGIN_MS, first, final, max(m.queue_ms for m, _ in answered),
                 mean(ious), end.status, end_iou, after_iou))
        self.assertEqual(received, len(sent))                  # nothing lost in transport
        self.assertEqual(processed + dropped, received)        # tracked or counted
        self.assertEqual(len(answered), processed)             # one answer per tracked frame
        self.assertGreater(dropped, 0)                         # the run was too fast to track
        self.assertLess(max(lat), bound)                       # bounded: no queue
        self.assertLess(final, first + GROWTH_MARGIN_MS)       # not growing
        self.assertNotEqual(end.status, TrackedObject.STATUS_NO_TARGET)
        self.assertEqual(end.error, "")
        self.assertEqual(after[0].track_id, end.track_id + 1)
        self.assertGreaterEqual(after_iou, AFTER_IOU_FLOOR)

    def test_1_five_times_real_time(self):
        self.run_speed(5.0)

    def test_2_ten_times_real_time(self):
        self.run_speed(10.0)


if __name__ == "__main__":
    rospy.init_node("test_fast_playback")
    rostest.rosrun("sht_tracker", "fast_playback", FastPlaybackTest, sys.argv)
