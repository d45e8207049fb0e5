#!/usr/bin/python3
"""rostest: scripts/select_target.py driven for real on a virtual X display.

Starts Xvfb, publishes one frame of the bundled bag (latched; compressed or decoded), runs the
tool, drags a box with xdotool (mouse down, moves, mouse up, Enter) and checks the 2-point
PolygonStamped it publishes on /sht_tracker/init: the dragged corners in image pixels and the
frame's header. Then Esc (cancel: exit 0, nothing sent) and no frames at all (exit 1, an error
naming the topic).
"""
import copy
import os
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import PolygonStamped
from sensor_msgs.msg import CompressedImage, Image

import ros_test_utils as util
from ros_test_utils import bag_player

TOOL = os.path.join(util.HERE, "..", "..", "scripts", "select_target.py")
TITLE = "select target"


class Display(object):
    """An Xvfb server on a display number it picks itself (-displayfd)."""

    def __init__(self):
        read_fd, write_fd = os.pipe()
        self.proc = subprocess.Popen(
            ["Xvfb", "-displayfd", str(write_fd), "-screen", "0", "1280x1024x24", "-nolisten",
             "tcp"], pass_fds=(write_fd,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(write_fd)
        with os.fdopen(read_fd) as f:
            number = f.readline().strip()
        if not number:
            raise RuntimeError("Xvfb did not start (is the xvfb package installed?)")
        self.name = ":" + number

    def close(self):
        self.proc.terminate()
        self.proc.wait(10)


class SelectTargetTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.display = Display()
        cls.env = dict(os.environ, DISPLAY=cls.display.name, QT_QPA_PLATFORM="xcb")
        frames, truth = util.load_bundled_bag(max_frames=1)
        cls.frame = frames[0]
        cls.inits = []
        cls.cond = threading.Condition()
        cls.init_sub = rospy.Subscriber("/sht_tracker/init", PolygonStamped, cls._on_init)
        # Latched like a camera's last frame: the tool gets it whenever it subscribes.
        cls.compressed_pub = rospy.Publisher("/camera/image_raw/compressed", CompressedImage,
                                             queue_size=1, latch=True)
        cls.raw_pub = rospy.Publisher("/camera/raw_only", Image, queue_size=1, latch=True)
        cls.compressed_pub.publish(cls.frame)
        # Its own header (to_image_msg keeps the one it is given) with another stamp.
        raw = bag_player.to_image_msg(bag_player.decode(cls.frame), copy.deepcopy(cls.frame.header))
        raw.header.stamp = rospy.Time(1700000000, 250000000)
        cls.raw_frame = raw
        cls.raw_pub.publish(raw)

    @classmethod
    def tearDownClass(cls):
        cls.display.close()

    @classmethod
    def _on_init(cls, msg):
        with cls.cond:
            cls.inits.append(msg)
            cls.cond.notify_all()

    def start_tool(self, *args):
        log = tempfile.TemporaryFile(mode="w+")
        proc = subprocess.Popen(["/usr/bin/python3", TOOL] + list(args), env=self.env,
                                stdout=log, stderr=subprocess.STDOUT)
        return proc, log

    def finish(self, proc, log, timeout=30.0):
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        log.seek(0)
        text = log.read()
        print(text)
        return proc.returncode, text

    def xdo(self, *args):
        return subprocess.run(["xdotool"] + list(args), env=self.env, check=True, timeout=30,
                              stdout=subprocess.PIPE, universal_newlines=True).stdout

    def window(self):
        out = self.xdo("search", "--sync", "--onlyvisible", "--name", "^%s$" % TITLE)
        wid = out.split()[0]
        time.sleep(1.0)  # the window maps before Qt has drawn the image and takes input
        return wid

    def drag(self, wid, start, end):
        self.xdo("mousemove", "--window", wid, str(start[0]), str(start[1]))
        self.xdo("mousedown", "1")
        for k in range(1, 6):  # intermediate moves: the selector follows motion events
            x = start[0] + (end[0] - start[0]) * k // 5
            y = start[1] + (end[1] - start[1]) * k // 5
            self.xdo("mousemove", "--window", wid, str(x), str(y))
            time.sleep(0.05)
        self.xdo("mouseup", "1")
        time.sleep(0.2)

    def wait_inits(self, count, timeout):
        deadline = time.time() + timeout
        with self.cond:
            while len(self.inits) < count and time.time() < deadline:
                self.cond.wait(0.1)
            return list(self.inits)

    def test_1_dragged_box_is_sent_stamped_with_the_frame(self):
        before = len(self.wait_inits(0, 0))
        proc, log = self.start_tool("image:=/camera/image_raw", "_compressed:=true",
                                    "_timeout:=20")
        wid = self.window()
        geometry = self.xdo("getwindowgeometry", "--shell", wid)
        print("window %s: %s" % (wid, geometry.replace("\n", " ")))
        self.assertIn("WIDTH=720", geometry)  # shown 1:1, no tool bar
        self.assertIn("HEIGHT=400", geometry)
        self.drag(wid, (200, 100), (380, 250))
        self.xdo("key", "Return")
        code, text = self.finish(proc, log)
        self.assertEqual(code, 0, text)
        inits = self.wait_inits(before + 1, 10.0)
        self.assertEqual(len(inits), before + 1, "no init published")
        msg = inits[-1]
        print("init published: stamp %d.%09d frame_id %r points %s" % (
            msg.header.stamp.secs, msg.header.stamp.nsecs, msg.header.frame_id,
            [(p.x, p.y) for p in msg.polygon.points]))
        self.assertEqual(msg.header.stamp, self.frame.header.stamp)
        self.assertEqual(msg.header.frame_id, self.frame.header.frame_id)
        self.assertEqual(len(msg.polygon.points), 2)
        p0, p1 = msg.polygon.points
        for got, want in ((p0.x, 200), (p0.y, 100), (p1.x, 380), (p1.y, 250)):
            self.assertLessEqual(abs(got - want), 2.0, "corner %s, dragged %s" % (got, want))

    def test_2_raw_image_and_escape_sends_nothing(self):
        before = len(self.wait_inits(0, 0))
        proc, log = self.start_tool("image:=/camera/raw_only", "_timeout:=20")
        wid = self.window()
        self.drag(wid, (50, 50), (150, 120))
        self.xdo("key", "Escape")
        code, text = self.finish(proc, log)
        self.assertEqual(code, 0, text)
        self.assertIn("cancelled", text)
        self.assertEqual(len(self.wait_inits(before + 1, 2.0)), before, "an init was sent")

    def test_2b_raw_image_box_in_frame_pixels(self):
        before = len(self.wait_inits(0, 0))
        proc, log = self.start_tool("image:=/camera/raw_only", "_timeout:=20")
        wid = self.window()
        self.drag(wid, (600, 300), (500, 200))  # dragged up-left: the box is still x, y, w, h
        self.xdo("key", "space")
        code, text = self.finish(proc, log)
        self.assertEqual(code, 0, text)
        inits = self.wait_inits(before + 1, 10.0)
        self.assertEqual(len(inits), before + 1, "no init published")
        msg = inits[-1]
        self.assertEqual(msg.header.stamp, self.raw_frame.header.stamp)
        p0, p1 = msg.polygon.points
        for got, want in ((p0.x, 500), (p0.y, 200), (p1.x, 600), (p1.y, 300)):
            self.assertLessEqual(abs(got - want), 2.0, "corner %s, dragged %s" % (got, want))

    def test_3_no_frames_is_an_error_naming_the_topic(self):
        before = len(self.wait_inits(0, 0))
        proc, log = self.start_tool("image:=/camera/nothing_here", "_timeout:=2")
        code, text = self.finish(proc, log)
        self.assertEqual(code, 1, text)
        self.assertIn("no frame on /camera/nothing_here", text)
        self.assertEqual(len(self.wait_inits(before, 0)), before)


if __name__ == "__main__":
    rospy.init_node("test_select_target")
    rostest.rosrun("sht_tracker", "select_target", SelectTargetTest, sys.argv)
