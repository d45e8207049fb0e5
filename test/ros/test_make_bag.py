#!/usr/bin/python3
"""scripts/make_bag.py: an OTB folder keeps its JPEG bytes, a video is encoded, the ground
truth goes into the bag (0-based corners, stamped like its frame) and next to it.

    test_make_bag.py [--gtest_output=xml:FILE]
"""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import cv2
import numpy as np
import rosbag
import rosunit

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
MAKE_BAG = os.path.join(ROOT, "scripts", "make_bag.py")
BIRD2 = os.path.join(ROOT, "test", "data", "sequences", "Bird2")


def run(*args):
    return subprocess.run(["/usr/bin/python3", MAKE_BAG] + list(args), stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, universal_newlines=True)


def read(path):
    topics = {}
    with rosbag.Bag(path) as bag:
        for topic, msg, t in bag.read_messages():
            topics.setdefault(topic, []).append((msg, t))
    return topics


class MakeBagTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="sht_make_bag_")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def test_otb_folder(self):
        out = os.path.join(self.dir, "b.bag")
        r = run("--sequence", BIRD2, "--output", out, "--max-frames", "5", "--raw",
                "--rate", "20", "--start", "100")
        self.assertEqual(r.returncode, 0, r.stdout)
        topics = read(out)
        self.assertEqual(sorted(topics), ["/camera/image_raw", "/camera/image_raw/compressed",
                                          "/groundtruth"])
        jpgs = sorted(os.listdir(os.path.join(BIRD2, "img")))[:5]
        with open(os.path.join(BIRD2, "groundtruth_rect.txt")) as f:
            truth = [[float(v) for v in line.split(",")] for line in f.read().splitlines()[:5]]
        for i, ((c, t), (raw, _), (gt, _)) in enumerate(zip(topics["/camera/image_raw/compressed"],
                                                           topics["/camera/image_raw"],
                                                           topics["/groundtruth"])):
            with open(os.path.join(BIRD2, "img", jpgs[i]), "rb") as f:
                self.assertEqual(bytes(c.data), f.read())  # the file's bytes as they are
            self.assertEqual(c.format, "bgr8; jpeg compressed bgr8")
            self.assertEqual(c.header.stamp.to_sec(), 100 + i / 20.0)
            self.assertEqual(t, c.header.stamp)
            self.assertEqual(c.header.frame_id, "camera")
            decoded = cv2.imdecode(np.frombuffer(c.data, np.uint8), cv2.IMREAD_UNCHANGED)
            self.assertEqual((raw.width, raw.height, raw.encoding), (720, 400, "bgr8"))
            self.assertEqual(bytes(raw.data), decoded.tobytes())
            x, y, w, h = truth[i]
            self.assertEqual(gt.header.stamp, c.header.stamp)
            self.assertEqual([(p.x, p.y) for p in gt.polygon.points],
                             [(x - 1, y - 1), (x - 1 + w, y - 1 + h)])
        with open(os.path.join(self.dir, "b_groundtruth.txt")) as f:
            copied = f.read().splitlines()
        with open(os.path.join(BIRD2, "groundtruth_rect.txt")) as f:
            self.assertEqual(copied, f.read().splitlines()[:5])

    def test_video(self):
        video = os.path.join(self.dir, "v.avi")
        writer = cv2.VideoWriter(video, cv2.VideoWriter_fourcc(*"MJPG"), 10, (64, 48))
        for i in range(6):
            frame = np.zeros((48, 64, 3), np.uint8)
            frame[10:20, 5 + 4 * i:15 + 4 * i] = (0, 200, 255)
            writer.write(frame)
        writer.release()
        gt = os.path.join(self.dir, "gt.txt")
        with open(gt, "w") as f:
            f.write("".join("%d,10,10,10\n" % (5 + 4 * i) for i in range(6)))
        out = os.path.join(self.dir, "v.bag")
        r = run("--video", video, "--groundtruth", gt, "--zero-based", "--output", out)
        self.assertEqual(r.returncode, 0, r.stdout)
        topics = read(out)
        self.assertEqual(sorted(topics), ["/camera/image_raw/compressed", "/groundtruth"])
        self.assertEqual(len(topics["/camera/image_raw/compressed"]), 6)
        for i, ((c, _), (g, _)) in enumerate(zip(topics["/camera/image_raw/compressed"],
                                                 topics["/groundtruth"])):
            image = cv2.imdecode(np.frombuffer(c.data, np.uint8), cv2.IMREAD_UNCHANGED)
            self.assertEqual(image.shape, (48, 64, 3))
            self.assertEqual(c.header.stamp.to_sec(), 1600000000.0 + i / 10.0)
            self.assertEqual([(p.x, p.y) for p in g.polygon.points],
                             [(5 + 4 * i, 10), (15 + 4 * i, 20)])

    def test_bad_arguments_are_refused(self):
        r = run("--sequence", BIRD2, "--output", os.path.join(self.dir, "x.bag"), "--rate", "0")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("--rate 0 must be positive", r.stdout)
        r = run("--video", os.path.join(self.dir, "missing.avi"), "--output",
                os.path.join(self.dir, "y.bag"))
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("cannot open video", r.stdout)


if __name__ == "__main__":
    rosunit.unitrun("sht_tracker", "make_bag", MakeBagTest, sys.argv)
