#!/usr/bin/python3
"""rostest: unloading and reloading the tracker nodelet in a running manager.

Three cycles of: load /sht_tracker (sht_tracker/TrackerNodelet) into /reload_manager, init,
track 8 frames frame by frame, then unload it -- in cycles 2 and 3 while a thread is publishing
frames at 30 Hz (so the unload meets a frame in work and frames arriving). Loading and unloading
go through the manager's ~load_nodelet and ~unload_nodelet services, called by the nodelet tool
(`nodelet load ... --no-bond`, `nodelet unload NAME MANAGER`): Debian's Python bindings of the
nodelet services (python3-nodelet) are not a dependency of the package.
Checked: every load and unload succeeds, the manager stays up (same process, answers on its
XML-RPC API and still offers its services), the nodelet's topics are gone after an unload and
no answer arrives after it, and after each reload the nodelet accepts an init (track_id 1: a new
instance) and tracks (mean IoU over the 8 frames measured and printed, floor below).
"""
import subprocess
import sys
import threading
import time
import unittest
import xmlrpc.client

import rosgraph
import rospy
import rostest

import ros_test_utils as util
from ros_test_utils import bag_player
from sht_tracker.msg import TrackedObject

MANAGER = "/reload_manager"
NAME = "/sht_tracker"
# Mean IoU of the 8 tracked frames after each (re)load, from the first frame of the bundled bag:
# measured 0.8168 at 6bb4542 in each cycle (the same frames: deterministic); floor = -0.10,
# rounded down.
IOU_FLOOR = 0.71


class NodeletReloadTest(unittest.TestCase):
    clock = 4000000000.0

    @classmethod
    def setUpClass(cls):
        cls.frames, cls.truth = util.load_bundled_bag(20)
        for srv in ("load_nodelet", "unload_nodelet", "list"):
            rospy.wait_for_service(MANAGER + "/" + srv, 60.0)
        cls.master = rosgraph.Master(rospy.get_name())
        cls.manager_pid = cls.manager_alive()

    @classmethod
    def manager_alive(cls):
        """The manager's pid (through its XML-RPC API), after checking it offers its services."""
        for srv in ("load_nodelet", "unload_nodelet", "list"):
            rospy.wait_for_service(MANAGER + "/" + srv, 10.0)
        uri = cls.master.lookupNode(MANAGER)
        code, _, pid = xmlrpc.client.ServerProxy(uri).getPid(rospy.get_name())
        assert code == 1, "the manager does not answer"
        return pid

    def publishers(self, topic):
        pubs, _, _ = self.master.getSystemState()
        return [n for t, nodes in pubs if t == topic for n in nodes]

    def replay(self):
        NodeletReloadTest.clock += 1000.0
        offset = NodeletReloadTest.clock - self.frames[0].header.stamp.to_sec()
        return bag_player.shifted(self.frames, self.truth, offset)

    def stream(self, player, frames, stop):
        """Publishes `frames` (restamped, cycling) at 30 Hz until `stop` is set."""
        k = 0
        while not stop.is_set() and not rospy.is_shutdown():
            NodeletReloadTest.clock += 1.0 / 30.0
            player.publish_image(bag_player.restamped(frames[k % len(frames)],
                                                      NodeletReloadTest.clock))
            k += 1
            time.sleep(1.0 / 30.0)

    def test_unload_and_reload_three_times(self):
        player = bag_player.FramePlayer("compressed")
        for cycle in range(3):
            t0 = time.time()
            # The loader calls ~load_nodelet and then only waits (no bond: it is not the one that
            # unloads); it fails the load if the service call fails.
            loader = subprocess.Popen(
                ["rosrun", "nodelet", "nodelet", "load", "sht_tracker/TrackerNodelet", MANAGER,
                 "--no-bond", "__name:=" + NAME.lstrip("/"), "image:=/camera/image_raw"])
            self.assertTrue(player.wait_for_tracker(60.0),
                            "cycle %d: the reloaded nodelet did not connect" % cycle)
            frames, truth = self.replay()
            results = bag_player.play_sequence(player, frames[:8], truth, 0, timeout=60.0)
            self.assertTrue(results[0].init_frame)
            self.assertEqual(results[0].track_id, 1)  # a new instance: the first track
            for r in results[1:]:
                self.assertEqual(r.error, "")
                self.assertNotEqual(r.status, TrackedObject.STATUS_NO_TARGET)
            miou = util.mean_iou(results[1:], frames[1:8], truth)
            flowing = cycle > 0
            stop = threading.Event()
            streamer = None
            if flowing:
                streamer = threading.Thread(target=self.stream, args=(player, frames[8:], stop))
                streamer.start()
                # Unload once frames are being answered: one in work, one waiting.
                deadline = time.time() + 30.0
                base = results[-1].frames_processed
                while time.time() < deadline:
                    with player._cond:
                        latest = max((m.frames_processed for a in player._answers.values()
                                      for _, m in a), default=0)
                    if latest >= base + 3:
                        break
                    time.sleep(0.01)
            with player._cond:
                streamed = sum(1 for a in player._answers.values() for _, m in a
                               if m.frames_processed > results[-1].frames_processed)
            u0 = time.time()
            rc = subprocess.call(["rosrun", "nodelet", "nodelet", "unload", NAME, MANAGER])
            unload_s = time.time() - u0
            t_unloaded = time.time()
            self.assertIsNone(loader.poll(), "cycle %d: the loader exited early" % cycle)
            loader.terminate()
            loader.wait()
            self.assertEqual(rc, 0, "cycle %d: unload_nodelet failed" % cycle)
            if streamer:
                time.sleep(1.0)  # frames keep coming after the unload
                stop.set()
                streamer.join()
            # The manager is alive (the same process), the nodelet's topics are gone and
            # nothing answers after the unload.
            self.assertEqual(self.manager_alive(), self.manager_pid)
            self.assertEqual(self.publishers(NAME + "/track"), [])
            time.sleep(0.5)
            with player._cond:
                late = [t for a in player._answers.values() for t, _ in a if t > t_unloaded + 0.2]
            print("cycle %d (%s): load to 8 frames tracked %.2f s, mean IoU %.4f, unload %.3f s, "
                  "answers after unload %d"
                  % (cycle + 1, "frames flowing, %d answered before the unload" % streamed
                     if flowing else "idle", u0 - t0, miou, unload_s, len(late)))
            self.assertEqual(late, [])
            self.assertGreaterEqual(miou, IOU_FLOOR)
            util.wait_until_unsubscribed(["/sht_tracker/init"], 10.0)
            player.forget()


if __name__ == "__main__":
    rospy.init_node("test_nodelet_reload")
    rostest.rosrun("sht_tracker", "nodelet_reload", NodeletReloadTest, sys.argv)
