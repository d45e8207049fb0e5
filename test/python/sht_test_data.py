"""What the Python tests share: the bundled sequences, the runner that links the module's core,
and a tracking loop over the module."""
import os

import cv2

SOURCE_DIR = os.environ.get("SHT_SOURCE_DIR",
                            os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
SEQUENCES = os.path.join(SOURCE_DIR, "test", "data", "sequences")
# sht_track_portable (or a portable sht_track): "" when the build has none.
RUNNER = os.environ.get("SHT_TRACK_RUNNER", "")


def frame_paths(sequence):
    folder = os.path.join(SEQUENCES, sequence, "img")
    return [os.path.join(folder, n) for n in sorted(os.listdir(folder)) if n.endswith(".jpg")]


def read_frames(sequence, count=None):
    """The sequence's frames as sht_track reads them (cv2.IMREAD_UNCHANGED)."""
    paths = frame_paths(sequence)[:count]
    return [cv2.imread(p, cv2.IMREAD_UNCHANGED) for p in paths]


def groundtruth(sequence, name="groundtruth_rect.txt"):
    """The 1-based OTB boxes."""
    with open(os.path.join(SEQUENCES, sequence, name)) as f:
        return [tuple(float(v) for v in line.replace("\t", ",").split(","))
                for line in f if line.strip()]


def zero_based(box):
    x, y, w, h = box
    return (x - 1.0, y - 1.0, w, h)


def track(tracker, frames, box):
    """init on frames[0], update on the rest: the results."""
    results = [tracker.init(frames[0], box)]
    results += [tracker.update(f) for f in frames[1:]]
    return results


def boxes(results):
    return [r.box for r in results]
