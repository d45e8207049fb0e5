"""The Python module's API on a few real frames (Bird2): results, frames of every kind, bad input
with its message, parameters, answer/learn, MultiTracker, the cv2-style shim and threads."""
import os
import re
import subprocess
import sys
import threading
import time

import cv2
import numpy as np
import pytest

import sht_tracker
from sht_tracker import AffineState, MultiTracker, Tracker, TrackerSHT
from sht_test_data import RUNNER, boxes, groundtruth, read_frames, track, zero_based

FRAMES = read_frames("Bird2", 8)
BOX = zero_based(groundtruth("Bird2")[0])
# A second target for the multi-target tests: the textured area left of the bird.
OTHER_BOX = (20.0, 150.0, 80.0, 70.0)
STATUSES = {"tracking", "low_confidence", "lost", "no_target"}


@pytest.fixture(scope="module")
def reference():
    """Default parameters on FRAMES from BOX: the boxes every equivalent run must give."""
    return boxes(track(Tracker(), FRAMES, BOX))


# ---- import -------------------------------------------------------------------------------------

def test_module_and_messages_share_the_package():
    assert sht_tracker.core_build == "portable"
    if os.environ.get("SHT_ROS", "ON") in ("ON", "1", "TRUE"):
        from sht_tracker.msg import TrackedObject  # the generated messages, same package
        assert hasattr(TrackedObject(), "box")
        from sht_tracker.cfg import TrackerConfig  # and dynamic_reconfigure's
        assert "num_particles" in TrackerConfig.defaults


# ---- results ------------------------------------------------------------------------------------

def test_result_fields():
    t = Tracker()
    r0 = t.init(FRAMES[0], BOX)
    assert r0.ok and r0.error == ""
    assert r0.status == "tracking"
    assert r0.box == pytest.approx(BOX, abs=1e-9)
    assert t.tracking and t.frame_size == (720, 400)
    r = t.update(FRAMES[1])
    assert r.ok and r.error == "" and r.status in STATUSES
    assert isinstance(r.box, tuple) and len(r.box) == 4 and all(isinstance(v, float) for v in r.box)
    assert 0.0 <= r.confidence <= 1.0
    assert isinstance(r.corners, np.ndarray) and r.corners.shape == (4, 2)
    assert r.corners.dtype == np.float64
    # Corners TL, TR, BR, BL of the affine box: their bounding box is the axis-aligned box here.
    x, y, w, h = r.box
    assert r.corners[:, 0].min() == pytest.approx(x, abs=0.5)
    assert r.corners[:, 1].max() == pytest.approx(y + h, abs=0.5)
    for stage in ("l2rls", "saliency", "total"):  # the others only on the frames they run
        assert stage in r.timings_ms and r.timings_ms[stage] >= 0.0
    assert "total" in r.timings_ms and "l2rls" in r.cpu_timings_ms
    assert r.search_case in ("local_only", "accept_candidate", "local_at_candidate", "local_at_last")
    assert isinstance(r.state, AffineState) and r.state.scale > 0
    assert "ok=True" in repr(r)


def test_update_before_init_and_after_stop():
    t = Tracker()
    r = t.update(FRAMES[0])
    assert r.status == "no_target"
    t.init(FRAMES[0], BOX)
    t.stop()
    assert not t.tracking
    assert t.update(FRAMES[1]).status == "no_target"


def test_init_from_an_affine_state(reference):
    x, y, w, h = BOX
    template = Tracker().params()["template_size"]
    # The centre of pixels x .. x + w - 1 (the core's box <-> state convention).
    state = AffineState(cx=x + (w - 1) / 2, cy=y + (h - 1) / 2, scale=w / template, aspect=h / w)
    r = Tracker().init(FRAMES[0], state)
    assert r.ok, r.error
    assert r.box == pytest.approx(BOX, abs=1e-6)


# ---- frames -------------------------------------------------------------------------------------

def test_same_frames_give_the_same_boxes(reference):
    assert boxes(track(Tracker(), FRAMES, BOX)) == reference


def test_uint16_is_scaled_as_the_core_scales_it(reference):
    # The core divides 16-bit frames by 257: v * 257 gives v back exactly.
    frames16 = [f.astype(np.uint16) * 257 for f in FRAMES]
    assert boxes(track(Tracker(), frames16, BOX)) == reference


def test_bgra_gives_the_bgr_boxes(reference):
    bgra = [cv2.cvtColor(f, cv2.COLOR_BGR2BGRA) for f in FRAMES]
    assert bgra[0].shape == (400, 720, 4)
    assert boxes(track(Tracker(), bgra, BOX)) == reference


def test_grey_hxw_and_hxwx1_agree():
    grey = [cv2.cvtColor(f, cv2.COLOR_BGR2GRAY) for f in FRAMES]
    a = boxes(track(Tracker(), grey, BOX))
    b = boxes(track(Tracker(), [g[:, :, np.newaxis] for g in grey], BOX))
    assert a == b
    assert all(r.ok for r in track(Tracker(), grey, BOX))


def test_contiguous_frames_and_crops_are_read_in_place():
    assert sht_tracker.frame_read_in_place(FRAMES[0])
    assert sht_tracker.frame_read_in_place(FRAMES[0][10:-10, 20:-20])  # a crop: rows at a step
    assert sht_tracker.frame_read_in_place(cv2.cvtColor(FRAMES[0], cv2.COLOR_BGR2GRAY))
    assert sht_tracker.frame_read_in_place(FRAMES[0].astype(np.uint16))


def test_read_only_frames_are_read_in_place(reference):
    # The core only reads the caller's pixels.
    frames = [f.copy() for f in FRAMES]
    for f in frames:
        f.flags.writeable = False
    assert sht_tracker.frame_read_in_place(frames[0])
    assert boxes(track(Tracker(), frames, BOX)) == reference
    assert all(np.array_equal(a, b) for a, b in zip(frames, FRAMES))


@pytest.mark.parametrize("view", [
    lambda f: f[:, ::2],            # every other column
    lambda f: f[::-1],              # flipped upside down: negative row stride
    lambda f: f[..., ::-1],         # RGB view of BGR: negative channel stride
    lambda f: np.asfortranarray(f),
    lambda f: f.astype(">u2"),      # big-endian 16-bit
], ids=["strided_columns", "flipped_rows", "reversed_channels", "fortran_order", "big_endian"])
def test_views_the_core_cannot_read_are_copied(view):
    views = [view(f) for f in FRAMES[:4]]
    assert not sht_tracker.frame_read_in_place(views[0])
    copies = [np.ascontiguousarray(v, dtype=v.dtype.newbyteorder("=")) for v in views]
    assert sht_tracker.frame_read_in_place(copies[0])
    x, y, w, h = BOX
    box = (x / 2, y, w / 2, h) if views[0].shape[1] == 360 else BOX
    a = track(Tracker(), views, box)
    b = track(Tracker(), copies, box)
    assert all(r.ok for r in a), [r.error for r in a]
    assert boxes(a) == boxes(b)


BAD_FRAMES = [
    (None, "image is None"),
    ([[0] * 16] * 16, "image is a list, not a numpy array"),
    ("frame.jpg", "image is a str, not a numpy array"),
    (np.zeros((400, 720, 3), np.float32), "image depth 32F is not supported"),
    (np.zeros((400, 720), np.float64), "image depth 64F is not supported"),
    (np.zeros((400, 720), np.float16), "image depth 16F is not supported"),
    (np.zeros((400, 720), np.int8), "image depth 8S is not supported"),
    (np.zeros((400, 720), np.int16), "image depth 16S is not supported"),
    (np.zeros((400, 720), np.int32), "image depth 32S is not supported"),
    (np.zeros((400, 720), np.int64), "image dtype int64 is not supported"),
    (np.zeros((400, 720), np.uint32), "image dtype uint32 is not supported"),
    (np.zeros((400, 720), np.bool_), "image dtype bool is not supported"),
    (np.zeros((400, 720), np.complex64), "image dtype complex64 is not supported"),
    (np.zeros((400, 720), object), "image dtype object is not supported"),
    (np.zeros((400, 720, 2), np.uint8), "image has 2 channels, expected 1, 3 or 4"),
    (np.zeros((400, 720, 5), np.uint8), "image has 5 channels, expected 1, 3 or 4"),
    (np.zeros((400, 720, 1000), np.uint8), "image has 1000 channels, expected 1, 3 or 4"),
    (np.zeros(720, np.uint8), "image array has 1 dimensions, expected 2 (HxW) or 3 (HxWxC)"),
    (np.zeros((2, 400, 720, 3), np.uint8), "image array has 4 dimensions"),
    (np.uint8(7), "image is a uint8, not a numpy array"),
    (np.zeros((0, 720, 3), np.uint8), "empty image"),
    (np.zeros((400, 720, 0), np.uint8), "empty image"),
    (np.zeros((4, 4), np.uint8), "image size 4x4 is outside the supported range"),
    (np.zeros((8, 20000), np.uint8), "image size 20000x8 is outside the supported range"),
]


@pytest.mark.parametrize("frame,message", BAD_FRAMES, ids=[m for _, m in BAD_FRAMES])
def test_bad_frames_are_rejected_with_their_message(frame, message, reference):
    t = Tracker()
    r = t.init(frame, BOX)
    assert not r.ok and message in r.error, r.error
    assert not t.tracking
    # Mid-sequence: rejected, the state kept, the next frames tracked as without it.
    t.init(FRAMES[0], BOX)
    last = t.update(FRAMES[1])
    got = [last.box]
    r = t.update(frame)
    assert not r.ok and message in r.error, r.error
    # The core's answer to a frame it rejects: its status and last estimate.
    assert r.status == last.status and r.box == last.box
    r = t.answer(frame)
    assert not r.ok and message in r.error and not t.learning_pending
    got += [t.update(f).box for f in FRAMES[2:]]
    assert got == reference[1:]


def test_frame_of_another_size_stops_tracking():
    t = Tracker()
    t.init(FRAMES[0], BOX)
    r = t.update(FRAMES[1][:200, :300])
    assert not r.ok and "image size changed from 720x400 to 300x200" in r.error, r.error
    assert t.update(FRAMES[1]).status == "no_target"


BAD_BOXES = [
    ((1.0, 2.0, 3.0), "box must be (x, y, w, h), four numbers, or an AffineState; got 3 values"),
    (None, "box must be (x, y, w, h), four numbers, or an AffineState; got a NoneType"),
    ("1234", "got a str"),
    ((1, 2, "a", 4), "got (1, 2, 'a', 4)"),
    ((float("nan"), 218.0, 69.0, 73.0), "has a non-finite value"),
    ((81.0, 217.0, 1.0, 73.0), "init box 1x73 is smaller than the minimum 2x2"),
    ((5000.0, 217.0, 69.0, 73.0), "lies less than half inside the 720x400 image"),
    (AffineState(cx=100, cy=100, scale=-1.0), "scale = -1 must be > 0"),
]


@pytest.mark.parametrize("box,message", BAD_BOXES, ids=[m for _, m in BAD_BOXES])
def test_bad_boxes_are_refused_with_their_message(box, message):
    t = Tracker()
    r = t.init(FRAMES[0], box)
    assert not r.ok and message in r.error, r.error
    assert not t.tracking


def test_an_array_box_is_accepted(reference):
    assert Tracker().init(FRAMES[0], np.array(BOX)).ok


# ---- parameters ---------------------------------------------------------------------------------

def list_params_names():
    if not RUNNER:
        pytest.skip("no sht_track_portable in this build")
    out = subprocess.run([RUNNER, "--list-params"], check=True, stdout=subprocess.PIPE,
                         universal_newlines=True).stdout
    return [line.split(" = ")[0] for line in out.splitlines() if " = " in line]


def test_parameter_names_are_those_of_list_params():
    names = list_params_names()
    assert len(names) > 50
    assert list(Tracker().params()) == names
    assert [row["name"] for row in sht_tracker.param_table()] == names
    assert sht_tracker.default_params() == Tracker().params()


BAD_PARAMS = [
    ({"no_such_parameter": 1}, ValueError, "unknown parameter 'no_such_parameter'"),
    ({"num_particles": 5}, ValueError, "num_particles: '5' is outside the allowed range [10, 5000]"),
    ({"sigma_x": -1.0}, ValueError, "sigma_x = -1 is outside the allowed range [0, 100]"),
    ({"num_particles": 10 ** 7}, ValueError,
     "num_particles: '10000000' is outside the allowed range [10, 5000]"),
    ({"num_particles": 60.5}, ValueError, "num_particles: '60.5' is not a whole number"),
    ({"use_refinement": 2}, ValueError, "use_refinement: '2' is not a boolean"),
    ({"sigma_x": "fast"}, ValueError, "sigma_x: 'fast' is not a number"),
    ({"sigma_x": float("nan")}, ValueError, "sigma_x = nan is outside the allowed range"),
    ({"lambda": 0.0}, ValueError, "lambda = 0 is outside the allowed range"),
    ({"template_size": 33}, ValueError, "template_size = 33 must be even"),
    ({"tau_low": 0.9}, ValueError, "tau_low < tau_weight < tau_high is required"),
    ({"num_particles": None}, TypeError, "num_particles: None (a NoneType) is not a number"),
    ({1: 2}, TypeError, "parameter names are strings"),
    ([("num_particles", 300)], TypeError, "params must be a dict"),
]


@pytest.mark.parametrize("params,error,message", BAD_PARAMS, ids=[m for _, _, m in BAD_PARAMS])
def test_bad_parameters_raise_with_the_core_message(params, error, message):
    with pytest.raises(error) as info:
        Tracker(params)
    assert message in str(info.value)
    with pytest.raises(error) as info:
        MultiTracker(params)
    assert message in str(info.value)
    # On a running tracker: refused, the old set stays.
    t = Tracker({"num_particles": 300})
    before = t.params()
    with pytest.raises(error) as info:
        t.set_params(params)
    assert message in str(info.value)
    assert t.params() == before


def test_every_problem_is_named():
    with pytest.raises(ValueError) as info:
        Tracker({"lambda": 0.0, "sigma_x": -1.0})
    assert "lambda = 0 is outside" in str(info.value) and "sigma_x = -1 is outside" in str(info.value)


def test_values_of_every_python_kind():
    t = Tracker({"num_particles": np.int64(300), "sigma_x": np.float32(4.0), "use_mirror": True,
                 "use_refinement": np.bool_(False), "seed": "7", "threads": 1.0})
    p = t.params()
    assert p["num_particles"] == 300 and isinstance(p["num_particles"], int)
    assert p["sigma_x"] == 4.0 and p["use_mirror"] is True and p["use_refinement"] is False
    assert p["seed"] == 7 and p["threads"] == 1


def test_set_params_changes_the_named_values_only():
    t = Tracker()
    t.set_params({"num_particles": 300})
    assert t.params()["num_particles"] == 300
    assert t.params()["sigma_x"] == sht_tracker.default_params()["sigma_x"]
    # A value that applies at the next init waits in pending_params.
    t.init(FRAMES[0], BOX)
    t.set_params({"template_size": 16})
    assert t.params()["template_size"] == 32 and t.pending_params()["template_size"] == 16
    t.init(FRAMES[0], BOX)
    assert t.params()["template_size"] == 16


def test_parameters_reach_the_core(reference):
    assert boxes(track(Tracker({"num_particles": 100, "seed": 3}), FRAMES, BOX)) != reference
    t = Tracker({"num_particles": 100, "seed": 3})
    t.set_params({"num_particles": 600})
    t.set_params({"seed": 1})  # reinit: applies at the init below
    assert boxes(track(t, FRAMES, BOX)) == reference


# ---- answer / learn -----------------------------------------------------------------------------

def test_answer_then_learn_gives_the_update_boxes(reference):
    t = Tracker()
    got = [t.init(FRAMES[0], BOX).box]
    for f in FRAMES[1:]:
        # A copy the test drops at once: the module keeps the frame until learn() has run.
        r = t.answer(f.copy())
        assert t.learning_pending
        t.learn(r)
        assert not t.learning_pending and "learn" in r.timings_ms
        got.append(r.box)
    assert got == reference
    # Without learn(): the next answer runs it first.
    t2 = Tracker()
    got = [t2.init(FRAMES[0], BOX).box] + [t2.answer(f.copy()).box for f in FRAMES[1:]]
    assert got == reference


# ---- MultiTracker -------------------------------------------------------------------------------

def test_multi_tracker_add_track_remove():
    alone1 = boxes(track(Tracker(), FRAMES, BOX))
    alone2 = boxes(track(Tracker(), FRAMES, OTHER_BOX))
    m = MultiTracker()
    assert m.add(1, FRAMES[0], BOX).ok
    assert m.add(2, FRAMES[0], OTHER_BOX).ok
    assert m.ids() == [1, 2] and len(m) == 2 and 2 in m and m.has(1)
    got1, got2 = [alone1[0]], [alone2[0]]
    for f in FRAMES[1:5]:
        res = m.track(f)
        assert res.ids == [1, 2] and len(res) == 2 and 1 in res
        assert set(res.results) == {1, 2}
        got1.append(res[1].box)
        got2.append(res[2].box)
        assert res.find(3) is None
        assert "total" in res.shared_timings_ms
    assert got1 == alone1[:5] and got2 == alone2[:5]
    # One target only, by id: the other is left as it is.
    res = m.track(FRAMES[5], ids=[2])
    assert res.ids == [2] and res[2].box == alone2[5]
    with pytest.raises(KeyError):
        res[1]
    res = m.update(FRAMES[5], ids=[1, 7])
    assert res[1].box == alone1[5]
    assert not res[7].ok and "7" in res[7].error
    # Remove one: the other tracks on with its own boxes.
    assert m.remove(1) and not m.remove(1) and not m.remove(5)
    assert m.ids() == [2] and m.state(1) is None and m.state(2) is not None
    res = m.track(FRAMES[6])
    assert res.ids == [2] and res[2].box == alone2[6]
    m.clear()
    assert len(m) == 0


def test_multi_tracker_bad_input():
    m = MultiTracker()
    r = m.add(0, FRAMES[0], BOX)
    assert not r.ok and r.error and m.ids() == []
    assert not m.add(1, None, BOX).ok and m.ids() == []
    assert not m.add(1, FRAMES[0], (1, 2)).ok and m.ids() == []
    m.add(1, FRAMES[0], BOX)
    m.add(2, FRAMES[0], OTHER_BOX)
    res = m.track(np.zeros((400, 720), np.float32))
    assert res.ids == [1, 2]
    assert all(not res[i].ok and "image depth 32F" in res[i].error for i in (1, 2))
    res = m.track(None, ids=[2, 9])
    assert not res[2].ok and "image is None" in res[2].error
    assert res[2].status == "tracking" and res[2].box == OTHER_BOX
    assert not res[9].ok and "9" in res[9].error and "None" not in res[9].error
    res = m.track(FRAMES[1])
    assert res[1].ok and res[2].ok
    with pytest.raises(ValueError):
        m.set_params({"num_particles": 1})
    m.set_params({"num_particles": 300})
    assert m.params()["num_particles"] == 300


def test_multi_tracker_answer_learn():
    alone = boxes(track(Tracker(), FRAMES[:4], BOX))
    m = MultiTracker()
    m.add(1, FRAMES[0], BOX)
    got = [alone[0]]
    for f in FRAMES[1:4]:
        res = m.answer(f.copy())
        assert m.learning_pending
        m.learn(res)
        got.append(res[1].box)
    assert got == alone


# ---- the cv2-style shim -------------------------------------------------------------------------

def cv2_style_loop(create, frames, bbox):
    """A loop as written for cv2's trackers (cv2.TrackerCSRT_create and the like)."""
    tracker = create()
    tracker.init(frames[0], bbox)
    out = []
    for frame in frames[1:]:
        ok, bbox = tracker.update(frame)
        if ok:
            p1 = (int(bbox[0]), int(bbox[1]))
            p2 = (int(bbox[0] + bbox[2]), int(bbox[1] + bbox[3]))
            cv2.rectangle(frame.copy(), p1, p2, (255, 0, 0), 2, 1)
        out.append((ok, bbox))
    return out


def test_shim_runs_a_cv2_loop_unchanged(reference):
    bbox = tuple(int(v) for v in BOX)
    if hasattr(cv2, "TrackerCSRT_create"):
        csrt = cv2_style_loop(cv2.TrackerCSRT_create, FRAMES, bbox)
        assert all(len(b) == 4 for _, b in csrt)
    sht = cv2_style_loop(TrackerSHT.create, FRAMES, bbox)
    assert all(ok for ok, _ in sht)
    assert all(isinstance(v, int) for _, b in sht for v in b)
    expected = boxes(track(Tracker(), FRAMES, bbox))[1:]
    assert [b for _, b in sht] == [tuple(int(round(v)) for v in e) for e in expected]
    assert sht_tracker.TrackerSHT_create is TrackerSHT.create


def test_shim_bad_input():
    t = TrackerSHT.create({"num_particles": 300})
    assert t.tracker.params()["num_particles"] == 300
    with pytest.raises(ValueError, match="image is None"):
        t.init(None, BOX)
    with pytest.raises(ValueError, match="lies less than half inside"):
        t.init(FRAMES[0], (5000, 5000, 50, 50))
    assert t.init(FRAMES[0], BOX) is True
    ok, bbox = t.update(FRAMES[1])
    assert ok
    ok2, bbox2 = t.update(np.zeros((400, 720), np.float64))
    assert not ok2 and bbox2 == bbox and "64F" in t.last_result.error
    with pytest.raises(ValueError, match="unknown parameter"):
        TrackerSHT.create({"bogus": 1})


# ---- threads ------------------------------------------------------------------------------------

def test_two_trackers_in_two_threads_give_their_boxes_alone():
    alone = {1: boxes(track(Tracker(), FRAMES, BOX)),
             2: boxes(track(Tracker({"seed": 5}), FRAMES, OTHER_BOX))}
    got, errors = {}, []

    def run(key, params, box):
        try:
            for _ in range(2):
                got.setdefault(key, []).append(boxes(track(Tracker(params), FRAMES, box)))
        except Exception as e:  # reported below: an assertion in a thread would be lost
            errors.append(e)

    threads = [threading.Thread(target=run, args=(1, None, BOX)),
               threading.Thread(target=run, args=(2, {"seed": 5}, OTHER_BOX))]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert not errors, errors
    assert got[1] == [alone[1], alone[1]] and got[2] == [alone[2], alone[2]]


def test_one_tracker_called_from_two_threads_is_not_torn():
    # Calls on one tracker are serialised (a lock per tracker): each frame is tracked whole.
    t = Tracker()
    t.init(FRAMES[0], BOX)
    results, errors = [], []

    def run():
        try:
            for f in FRAMES[1:]:
                results.append(t.update(f))
        except Exception as e:
            errors.append(e)

    threads = [threading.Thread(target=run) for _ in range(2)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert not errors and len(results) == 2 * (len(FRAMES) - 1)
    assert all(r.ok and r.status in STATUSES for r in results)


def test_messages_import_without_the_compiled_module():
    # A build without pybind11 has no _tracker: sht_tracker.msg must still import, and the
    # tracker's absence must be said, not hidden.
    if os.environ.get("SHT_ROS", "ON") not in ("ON", "1", "TRUE"):
        pytest.skip("no messages without ROS")
    code = """
import sys
sys.modules["sht_tracker._tracker"] = None  # what a failed import of the module gives
from sht_tracker.msg import TrackedObject
TrackedObject()
try:
    from sht_tracker import Tracker
except ImportError as e:
    print("refused: " + str(e))
"""
    run = subprocess.run([sys.executable, "-c", code], stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, universal_newlines=True)
    assert run.returncode == 0, run.stdout
    assert "refused: sht_tracker.Tracker: the compiled module sht_tracker._tracker did not load" \
        in run.stdout, run.stdout


def test_confidence_at():
    t = Tracker()
    assert np.isnan(t.confidence_at(FRAMES[1], BOX))  # not tracking
    t.init(FRAMES[0], BOX)
    c = t.confidence_at(FRAMES[1], BOX)
    assert 0.0 <= c <= 1.0
    with pytest.raises(ValueError, match="image depth 32F"):
        t.confidence_at(FRAMES[1].astype(np.float32), BOX)
    with pytest.raises(ValueError, match="box must be"):
        t.confidence_at(FRAMES[1], (1, 2))
    # Without changing the tracker: the next update is the one it gives without the call.
    alone = Tracker()
    alone.init(FRAMES[0], BOX)
    assert t.update(FRAMES[1]).box == alone.update(FRAMES[1]).box


def test_the_gil_is_released_while_the_core_runs():
    # With a long switch interval Python threads change hands only where the GIL is released:
    # one thread's update can then begin while the other's is inside the core only if the
    # module releases the GIL there. (An ordering check, not a timing one.)
    spans = {1: [], 2: []}

    def run(key, box):
        t = Tracker()
        t.init(FRAMES[0], box)
        for f in FRAMES[1:]:
            start = time.perf_counter()
            t.update(f)
            spans[key].append((start, time.perf_counter()))

    old = sys.getswitchinterval()
    sys.setswitchinterval(10.0)
    try:
        threads = [threading.Thread(target=run, args=(1, BOX)),
                   threading.Thread(target=run, args=(2, OTHER_BOX))]
        for th in threads:
            th.start()
        for th in threads:
            th.join()
    finally:
        sys.setswitchinterval(old)
    assert len(spans[1]) == len(spans[2]) == len(FRAMES) - 1
    assert any(a0 < b1 and b0 < a1 for a0, a1 in spans[1] for b0, b1 in spans[2])
