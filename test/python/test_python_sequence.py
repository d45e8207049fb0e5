"""The module against sht_track_portable, the runner built on the same (exported, portable) core:
same frames and parameters, the same boxes to the runner's printed precision (2 decimals). On the
bundled Bird2 (default and other parameters), two targets of Jogging at once (MultiTracker
against the runner's multi-target mode), and scripts/track_video.py on a video made of Bird2's
frames against the runner's --video mode."""
import os
import subprocess
import sys

import cv2
import pytest

from sht_tracker import MultiTracker, Tracker
from sht_test_data import (RUNNER, SEQUENCES, SOURCE_DIR, frame_paths, groundtruth, read_frames,
                           track, zero_based)

pytestmark = pytest.mark.skipif(not RUNNER, reason="no sht_track_portable in this build")


@pytest.fixture(autouse=True)
def one_opencv_thread():
    cv2.setNumThreads(0)  # as the runner


def run_runner(tmp_path, args):
    out = tmp_path / "runner.txt"
    run = subprocess.run([RUNNER] + args + ["--output", str(out), "--quiet"],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         universal_newlines=True)
    assert run.returncode == 0, run.stdout
    return out, run.stdout


def lines(path):
    with open(path) as f:
        return [line.strip() for line in f if line.strip()]


def formatted(boxes, offset):
    # As sht::writeBoxes: fixed, 2 decimals, in the input's convention (OTB: 1-based).
    return ["%.2f,%.2f,%.2f,%.2f" % (x + offset, y + offset, w, h) for x, y, w, h in boxes]


@pytest.mark.parametrize("params", [{}, {"num_particles": 300, "seed": 7, "use_mirror": True}],
                         ids=["defaults", "other_parameters"])
def test_bird2_boxes_equal_the_runner(tmp_path, params):
    args = ["--sequence", os.path.join(SEQUENCES, "Bird2")]
    for name, value in params.items():
        args += ["--set", "%s=%s" % (name, str(value).lower())]
    out, _ = run_runner(tmp_path, args)
    expected = lines(out)
    frames = read_frames("Bird2")
    truth = groundtruth("Bird2")
    results = track(Tracker(params), frames, zero_based(truth[0]))
    assert all(r.ok for r in results)
    got = formatted([truth[0]], 0.0) + formatted([r.box for r in results[1:]], 1.0)
    assert len(expected) == len(frames) == 99
    assert got == expected


def test_two_targets_equal_the_runners_multi_target_mode(tmp_path):
    # Jogging's two runners as OTB lays them out: groundtruth_rect.1.txt and .2.txt.
    seq = tmp_path / "Jogging"
    seq.mkdir()
    source = os.path.join(SEQUENCES, "Jogging_occlusion")
    os.symlink(os.path.join(source, "img"), str(seq / "img"))
    os.symlink(os.path.join(source, "groundtruth_rect.txt"), str(seq / "groundtruth_rect.1.txt"))
    os.symlink(os.path.join(source, "groundtruth_rect.2.txt"), str(seq / "groundtruth_rect.2.txt"))
    out, stdout = run_runner(tmp_path, ["--sequence", str(seq)])
    assert "targets=2" in stdout
    frames = read_frames("Jogging_occlusion")
    truths = {1: groundtruth("Jogging_occlusion"),
              2: groundtruth("Jogging_occlusion", "groundtruth_rect.2.txt")}
    multi = MultiTracker()
    for i in (1, 2):
        assert multi.add(i, frames[0], zero_based(truths[i][0])).ok
    tracked = {1: [], 2: []}
    for frame in frames[1:]:
        res = multi.track(frame)
        for i in (1, 2):
            assert res[i].ok, res[i].error
            tracked[i].append(res[i].box)
    for i in (1, 2):
        expected = lines(str(out).replace(".txt", ".%d.txt" % i))
        got = formatted([truths[i][0]], 0.0) + formatted(tracked[i], 1.0)
        assert got == expected, "target %d" % i


def test_track_video_script_equals_the_runner_on_a_video(tmp_path):
    # A small video of Bird2's first 30 frames, read back by both.
    video = str(tmp_path / "bird2.avi")
    frames = [cv2.imread(p) for p in frame_paths("Bird2")[:30]]
    writer = cv2.VideoWriter(video, cv2.VideoWriter_fourcc(*"MJPG"), 25.0, (720, 400))
    assert writer.isOpened()
    for f in frames:
        writer.write(f)
    writer.release()
    x, y, w, h = zero_based(groundtruth("Bird2")[0])
    init = "%g,%g,%g,%g" % (x, y, w, h)
    out, _ = run_runner(tmp_path, ["--video", video, "--init", init])
    boxes = str(tmp_path / "script.txt")
    annotated = str(tmp_path / "annotated.avi")
    script = os.path.join(SOURCE_DIR, "scripts", "track_video.py")
    run = subprocess.run([sys.executable, script, video, "--init", init, "--output", boxes,
                          "--video-out", annotated, "--quiet"],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         universal_newlines=True)
    assert run.returncode == 0, run.stdout
    assert "frames=30 " in run.stdout and "rejected=0" in run.stdout, run.stdout
    assert lines(boxes) == lines(out)
    capture = cv2.VideoCapture(annotated)
    count = 0
    while capture.read()[0]:
        count += 1
    assert count == 30


def test_track_video_script_on_an_otb_folder(tmp_path):
    # The first ground-truth line starts it (1-based, converted); boxes 0-based.
    boxes = str(tmp_path / "script.txt")
    script = os.path.join(SOURCE_DIR, "scripts", "track_video.py")
    run = subprocess.run([sys.executable, script, os.path.join(SEQUENCES, "Jogging_occlusion"),
                          "--output", boxes, "--set", "num_particles=300"],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         universal_newlines=True)
    assert run.returncode == 0, run.stdout
    truth = groundtruth("Jogging_occlusion")
    results = track(Tracker({"num_particles": 300}), read_frames("Jogging_occlusion"),
                    zero_based(truth[0]))
    assert lines(boxes) == formatted([r.box for r in results], 0.0)
    # A bad parameter is refused with the core's message.
    run = subprocess.run([sys.executable, script, os.path.join(SEQUENCES, "Bird2"),
                          "--output", boxes, "--set", "num_particles=5"],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         universal_newlines=True)
    assert run.returncode != 0 and "num_particles: '5' is outside the allowed range" in run.stdout
