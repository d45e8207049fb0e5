#!/usr/bin/python3
"""The package from an install space: `cmake --install` into a temporary folder (DESTDIR, so
nothing lands in the configured prefix), then, in an environment holding nothing of the build
or source tree, source its setup.bash and play the installed bundled bag through the installed
nodelet (the installed demo.launch, tracker.launch and bag_player.py), scored by the installed
sht_score.

Checks: the tools, the nodelet, launch files, scripts, headers and the bag are installed; the
package resolves to the install space; the exported core library holds no AVX (ymm/zmm)
instruction outside its AVX-512 loops chosen at run time (which it has, on x86-64), while the
installed native tool does (when SHT_NATIVE is on and the CPU has AVX), i.e. -march=native stays
out of what is exported; the exported CMake config names Eigen's include
folder; the track has every frame and a mean IoU above the floor. What is installed is the API:
the installed headers are the public ones alone, and a program that uses them, compiled and
linked against the install space and OpenCV only, tracks a synthetic target. The Python module: from the
install space alone, `from sht_tracker import Tracker` and `from sht_tracker.msg import
TrackedObject` both resolve there (the compiled module loading the installed core), and a run of
the installed module gives the devel space's boxes.

    test_install.py BUILD_DIR [--gtest_output=xml:FILE]
"""
import os
import platform
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import unittest

import rosunit

BUILD_DIR = None
# The core's API (include/sht_tracker); the stages' headers stay private (src/core/include).
PUBLIC_HEADERS = sorted(["geometry.hpp", "multi_tracker.hpp", "params.def", "params.hpp",
                         "tracker.hpp", "types.hpp"])
# A user's program: a textured square moving 2 px a frame, tracked through the public API alone.
USER_PROGRAM = r"""
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include "sht_tracker/geometry.hpp"
#include "sht_tracker/multi_tracker.hpp"
#include "sht_tracker/tracker.hpp"
int main() {
  cv::Mat frame(240, 320, CV_8UC3, cv::Scalar(90, 110, 70));
  cv::Mat square(40, 40, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(square, cv::RNG::UNIFORM, cv::Scalar::all(0), cv::Scalar::all(256));
  sht::Params params;
  std::string error;
  if (!params.set("seed", "3", &error)) return 1;
  sht::Tracker tracker(params);
  cv::Rect box(100, 80, 40, 40);
  square.copyTo(frame(box));
  if (!tracker.init(frame, cv::Rect2d(box)).ok) return 2;
  sht::TrackResult r;
  for (int k = 1; k <= 10; ++k) {
    cv::Mat f(240, 320, CV_8UC3, cv::Scalar(90, 110, 70));
    square.copyTo(f(cv::Rect(box.x + 2 * k, box.y, 40, 40)));
    r = tracker.update(f);
    if (!r.ok) return 3;
  }
  const cv::Rect2d b = sht::stateBox(r.state, tracker.params().template_size);
  std::printf("box %.1f %.1f %.1f %.1f status %s\n", b.x, b.y, b.width, b.height,
              sht::toString(r.status));
  return b.x > 110.0 && b.x < 130.0 ? 0 : 4;
}
"""
PYTHON_DIR = "lib/python3/dist-packages"
# Mean IoU of the installed nodelet on the bundled bag (the exported, portable core): measured
# 0.5305 at 6bb4542, the same as from the devel space (tracking.test);
# the same floor as there, for retuning of the core (the run itself is deterministic).
MIOU_FLOOR = 0.43


def cache_value(name):
    with open(os.path.join(BUILD_DIR, "CMakeCache.txt")) as f:
        for line in f:
            if line.startswith(name + ":"):
                return line.split("=", 1)[1].strip()
    return None


# The AVX-512 loops of the core, compiled for AVX-512F in every x86-64 build and run only where
# the CPU has it (src/core/avx512.hpp): the only code of the exported core allowed a ymm/zmm.
DISPATCHED = ("remapLinear16", "residualSums16", "transposeLanes16")


def avx_functions(path):
    """The functions (demangled) of the binary whose code uses a ymm or zmm register."""
    dump = subprocess.run(["objdump", "-d", "-C", "--no-show-raw-insn", path], check=True,
                          stdout=subprocess.PIPE, universal_newlines=True).stdout
    found, current = set(), None
    for line in dump.splitlines():
        label = re.match(r"^[0-9a-f]+ <(.*)>:$", line)
        if label:
            current = label.group(1)
        elif current and re.search(r"%[yz]mm\d", line):
            found.add(current)
    return found


def has_avx(path):
    """True when the binary's code uses a ymm or zmm register."""
    return bool(avx_functions(path))


class InstallTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="sht_install_test_")
        cls.install = subprocess.run(
            ["cmake", "--install", BUILD_DIR], env=dict(os.environ, DESTDIR=cls.tmp),
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
        cls.prefix = cls.tmp + cache_value("CMAKE_INSTALL_PREFIX")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def path(self, *parts):
        return os.path.join(self.prefix, *parts)

    def test_1_files_are_installed(self):
        self.assertEqual(self.install.returncode, 0, self.install.stdout[-3000:])
        for rel in ["setup.bash", "lib/libsht_tracker_core.so", "lib/libsht_tracker_nodelet.so",
                    "lib/sht_tracker/sht_track", "lib/sht_tracker/sht_bench",
                    "lib/sht_tracker/sht_tracker_node", "lib/sht_tracker/sht_score",
                    "lib/sht_tracker/bag_player.py", "lib/sht_tracker/select_target.py",
                    "include/sht_tracker/tracker.hpp", "share/sht_tracker/package.xml",
                    "share/sht_tracker/nodelet_plugins.xml",
                    "share/sht_tracker/launch/tracker.launch",
                    "share/sht_tracker/launch/play_bag.launch",
                    "share/sht_tracker/config/default.yaml",
                    "share/sht_tracker/test/data/bags/bird2.bag",
                    "share/sht_tracker/cmake/sht_trackerConfig.cmake",
                    "lib/sht_tracker/track_video.py",
                    PYTHON_DIR + "/sht_tracker/__init__.py",
                    PYTHON_DIR + "/sht_tracker/opencv_shim.py",
                    PYTHON_DIR + "/sht_tracker/msg/__init__.py"]:
            self.assertTrue(os.path.exists(self.path(rel)), rel + " not installed")
        modules = [n for n in os.listdir(self.path(PYTHON_DIR, "sht_tracker"))
                   if n.startswith("_tracker.") and n.endswith(".so")]
        self.assertEqual(len(modules), 1, "the compiled module is not installed")
        for rel in ["lib/sht_tracker/sht_track", "lib/sht_tracker/sht_bench",
                    "lib/sht_tracker/select_target.py", "lib/sht_tracker/track_video.py"]:
            self.assertTrue(os.access(self.path(rel), os.X_OK), rel + " not executable")

    def test_5_the_api_alone_is_installed_and_builds(self):
        include = self.path("include", "sht_tracker")
        # Beside them, catkin's generated message, service and config headers (NAME.h).
        installed = sorted(n for n in os.listdir(include) if n.endswith((".hpp", ".def")))
        self.assertEqual(installed, PUBLIC_HEADERS, "installed headers other than the API's")
        self.assertIn("TrackedObject.h", os.listdir(include))
        src = os.path.join(self.tmp, "user.cpp")
        exe = os.path.join(self.tmp, "user")
        with open(src, "w") as f:
            f.write(USER_PROGRAM)
        opencv = subprocess.run(["pkg-config", "--cflags", "--libs", "opencv4"], check=True,
                                stdout=subprocess.PIPE, universal_newlines=True).stdout.split()
        lib = self.path("lib")
        build = subprocess.run(["g++", "-std=c++17", "-O1", src, "-o", exe,
                                "-I" + self.path("include"), "-L" + lib, "-Wl,-rpath," + lib,
                                "-lsht_tracker_core"] + opencv,
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                               universal_newlines=True)
        self.assertEqual(build.returncode, 0, build.stdout[-3000:])
        run = subprocess.run([exe], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             universal_newlines=True, timeout=120)
        print(run.stdout)
        self.assertEqual(run.returncode, 0, run.stdout)

    def test_2_exported_core_is_not_native(self):
        core = self.path("lib", "libsht_tracker_core.so")
        avx = avx_functions(core)
        outside = sorted(f for f in avx if not any(d in f for d in DISPATCHED))
        self.assertEqual(outside, [], "the exported core uses AVX outside the loops chosen at run "
                                      "time: built with -march=native")
        if platform.machine() == "x86_64":
            # ... and it has those loops, for the CPUs with AVX-512.
            for d in DISPATCHED:
                self.assertTrue(any(d in f for f in avx), "no AVX-512 %s in the exported core" % d)
        with open("/proc/cpuinfo") as f:
            cpu_avx = " avx " in f.read().replace("\n", " ")
        if cache_value("SHT_NATIVE") in ("ON", "1", "TRUE") and cpu_avx:
            # The check itself can see AVX: the native tools have it.
            self.assertTrue(has_avx(self.path("lib", "sht_tracker", "sht_track")),
                            "sht_track has no AVX although SHT_NATIVE is on")
        config = open(self.path("share", "sht_tracker", "cmake", "sht_trackerConfig.cmake")).read()
        self.assertIn("eigen3", config, "the exported config does not carry Eigen's include folder")

    def test_3_nodelet_tracks_the_bag_from_the_install_space(self):
        out = os.path.join(self.tmp, "out")
        os.makedirs(out)
        probe = socket.socket()
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
        probe.close()
        share = self.path("share", "sht_tracker")
        script = """
set -e
source "{prefix}/setup.bash"
echo "package=$(rospack find sht_tracker)"
echo "player=$(catkin_find --first-only sht_tracker bag_player.py)"
echo "plugin=$(rospack plugins --attrib=plugin nodelet | grep '^sht_tracker ')"
roslaunch -p {port} sht_tracker demo.launch bag:={share}/test/data/bags/bird2.bag out_dir:={out} \
    > {out}/roslaunch.log 2>&1
rostopic echo -b {out}/tracks.bag -p --nostr --noarr /sht_tracker/track > {out}/track.csv
"{prefix}/lib/sht_tracker/sht_score" --track-csv {out}/track.csv \
    --groundtruth {share}/test/data/bags/bird2_groundtruth.txt
""".format(prefix=self.prefix, port=port, share=share, out=out)
        # Nothing of the build or the source tree: Debian's ROS under /usr and the install space.
        env = {"PATH": "/usr/bin:/bin", "HOME": self.tmp, "LANG": "C.UTF-8",
               "ROS_HOME": os.path.join(self.tmp, "ros_home"),
               "ROS_MASTER_URI": "http://localhost:%d" % port}
        run = subprocess.run(["bash", "-c", script], env=env, cwd=self.tmp,
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             universal_newlines=True, timeout=600)
        log = ""
        if os.path.exists(os.path.join(out, "roslaunch.log")):
            log = open(os.path.join(out, "roslaunch.log")).read()[-4000:]
        print(run.stdout)
        self.assertEqual(run.returncode, 0, run.stdout + log)
        self.assertIn("package=" + share, run.stdout)
        self.assertIn("player=" + self.path("lib", "sht_tracker", "bag_player.py"), run.stdout)
        self.assertIn("plugin=sht_tracker " + share + "/nodelet_plugins.xml", run.stdout)
        scores = dict(kv.split("=", 1) for kv in run.stdout.split() if "=" in kv)
        self.assertEqual(int(scores["frames"]), 99, run.stdout)
        miou = float(scores["miou"])
        print("install space: nodelet mean IoU %.4f on the bundled bag (floor %.2f)" %
              (miou, MIOU_FLOOR))
        self.assertGreaterEqual(miou, MIOU_FLOOR)

    def test_4_python_module_from_the_install_space(self):
        # A short run on synthetic frames (a textured square moving over a textured background,
        # seeded), printed to full precision by the module of each space.
        probe = os.path.join(self.tmp, "probe.py")
        with open(probe, "w") as f:
            f.write(PYTHON_PROBE)
        # Then the installed example on the probe's frames, written as an image folder.
        script = """
set -e
source "{prefix}/setup.bash"
/usr/bin/python3 {probe} {tmp}/frames
"{prefix}/lib/sht_tracker/track_video.py" {tmp}/frames --init 30,40,24,24 \\
    --output {tmp}/track_video.txt --video-out {tmp}/track_video.avi
""".format(prefix=self.prefix, probe=probe, tmp=self.tmp)
        env = {"PATH": "/usr/bin:/bin", "HOME": self.tmp, "LANG": "C.UTF-8",
               "ROS_HOME": os.path.join(self.tmp, "ros_home")}
        run = subprocess.run(["bash", "-c", script], env=env, cwd=self.tmp,
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             universal_newlines=True, timeout=300)
        print(run.stdout)
        self.assertEqual(run.returncode, 0, run.stdout)
        found = dict(line.split("=", 1) for line in run.stdout.splitlines() if "=" in line)
        package = self.path(PYTHON_DIR, "sht_tracker")
        for key in ("init", "module", "msg", "cfg", "core"):
            self.assertTrue(found[key].startswith(self.prefix), key + " = " + found[key])
        self.assertTrue(found["module"].startswith(package + "/_tracker."), found["module"])
        self.assertEqual(found["msg"], package + "/msg/__init__.py")
        self.assertEqual(found["core"], self.path("lib", "libsht_tracker_core.so"))
        self.assertEqual(found["core_build"], "portable")
        # The same run from the devel space: the same boxes.
        devel = subprocess.run([os.path.join(BUILD_DIR, "devel", "env.sh"), "/usr/bin/python3",
                                probe], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                               universal_newlines=True, timeout=300)
        self.assertEqual(devel.returncode, 0, devel.stdout)
        devel_found = dict(line.split("=", 1) for line in devel.stdout.splitlines() if "=" in line)
        self.assertFalse(devel_found["module"].startswith(self.prefix))
        self.assertEqual(found["boxes"], devel_found["boxes"])
        self.assertEqual(found["ok"], "10")
        self.assertIn("frames=11 ", run.stdout)
        self.assertIn("rejected=0", run.stdout)
        self.assertTrue(os.path.exists(os.path.join(self.tmp, "track_video.avi")))


# Run by test_4 in each space: where the package, its parts and the core come from, and the boxes.
PYTHON_PROBE = """
import os
import sys

import numpy as np
import sht_tracker
import sht_tracker.cfg
import sht_tracker.msg
from sht_tracker import Tracker
from sht_tracker.cfg import TrackerConfig
from sht_tracker.msg import TrackedObject

TrackedObject()
rng = np.random.default_rng(5)
background = rng.integers(60, 200, (120, 160, 3), dtype=np.uint8)
target = rng.integers(0, 256, (24, 24, 3), dtype=np.uint8)
frames = []
for k in range(11):
    frame = background.copy()
    frame[40 + k:64 + k, 30 + 2 * k:54 + 2 * k] = target
    frames.append(frame)
tracker = Tracker({"num_particles": 200})
results = [tracker.init(frames[0], (30.0, 40.0, 24.0, 24.0))]
results += [tracker.update(f) for f in frames[1:]]
with open("/proc/self/maps") as maps:
    core = [line.split()[-1] for line in maps if "libsht_tracker_core" in line][0]
print("init=" + sht_tracker.__file__)
print("module=" + sht_tracker._tracker.__file__)
print("msg=" + sht_tracker.msg.__file__)
print("cfg=" + sht_tracker.cfg.__file__)
print("core=" + core)
print("core_build=" + sht_tracker.core_build)
print("ok=%d" % sum(r.ok and r.status != "no_target" for r in results[1:]))
print("boxes=" + ";".join("%r,%r,%r,%r" % r.box for r in results))
if len(sys.argv) > 1:  # a folder to write the frames into
    import cv2
    os.makedirs(sys.argv[1])
    for k, frame in enumerate(frames):
        cv2.imwrite(os.path.join(sys.argv[1], "%04d.png" % (k + 1)), frame)
"""


if __name__ == "__main__":
    BUILD_DIR = os.path.abspath(sys.argv[1])
    rosunit.unitrun("sht_tracker", "install", InstallTest, sys.argv[1:])
