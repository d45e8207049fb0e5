#!/usr/bin/python3
"""The main job: scripts/demo.sh (the README's first command) on the built tree.

Runs it with SKIP_SETUP=1 into a temporary folder and checks that it prints the key=value score
line, that the nodelet's mean IoU on the bundled bag matches the sequence runner's on the same
frames within 0.02 and is above the measured floor, and that it wrote the track, the video and
the recorded topics, and stopped its ROS master.

    test_demo.py BUILD_DIR [--gtest_output=xml:FILE]
"""
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import unittest

import rosunit

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
BUILD_DIR = None

# Mean IoU measured on the bundled bag: 0.5305 at 6bb4542 (the colour merge on; 0.5586 without
# it); floor = measured - 0.10, rounded down, for retuning of the core (the run is deterministic).
MIOU_FLOOR = 0.43


def keys(line):
    return dict(kv.split("=", 1) for kv in line.split() if "=" in kv)


class DemoTest(unittest.TestCase):
    def test_demo_prints_scores_and_writes_outputs(self):
        out_dir = tempfile.mkdtemp(prefix="sht_demo_test_")
        try:
            env = dict(os.environ, BUILD_DIR=BUILD_DIR, OUT_DIR=out_dir, SKIP_SETUP="1",
                       ROS_HOME=os.path.join(out_dir, "ros_home"))
            env.pop("ROS_MASTER_URI", None)
            run = subprocess.run(["bash", os.path.join(ROOT, "scripts", "demo.sh")], env=env,
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                 universal_newlines=True, timeout=1200)
            self.assertEqual(run.returncode, 0, run.stdout)
            lines = run.stdout.strip().splitlines()
            scores = keys(lines[-1])
            for k in ("frames", "miou", "auc", "prec20", "center_error", "ms_per_frame",
                      "latency_ms", "dropped"):
                self.assertIn(k, scores, lines[-1])
            self.assertEqual(int(scores["frames"]), 99)
            self.assertEqual(int(scores["dropped"]), 0)
            runner = keys(open(os.path.join(out_dir, "runner.txt")).read())
            print("demo: " + lines[-1])
            print("runner: " + open(os.path.join(out_dir, "runner.txt")).read().strip())
            self.assertLessEqual(abs(float(scores["miou"]) - float(runner["miou"])), 0.02)
            self.assertGreaterEqual(float(scores["miou"]), MIOU_FLOOR)

            with open(os.path.join(out_dir, "track.txt")) as f:
                track = f.read().splitlines()
            self.assertEqual(len(track), 99)
            self.assertTrue(all(re.match(r"^[-0-9.]+(,[-0-9.]+){3}$", t) for t in track))
            self.assertGreater(os.path.getsize(os.path.join(out_dir, "track.avi")), 100000)
            self.assertGreater(os.path.getsize(os.path.join(out_dir, "tracks.bag")), 10000)

            # The master it started is gone: its port is free again.
            port = int(re.search(r":(\d+)", open(os.path.join(out_dir, "roslaunch.log")).read()
                                 .split("ROS_MASTER_URI=")[1]).group(1))
            probe = socket.socket()
            try:
                self.assertNotEqual(probe.connect_ex(("127.0.0.1", port)), 0)
            finally:
                probe.close()
        finally:
            shutil.rmtree(out_dir, ignore_errors=True)


if __name__ == "__main__":
    BUILD_DIR = os.path.abspath(sys.argv[1])
    rosunit.unitrun("sht_tracker", "demo", DemoTest, sys.argv[1:])
