#!/usr/bin/python3
"""Tracks one target through a video file or an image folder with the sht_tracker Python module,
writing the boxes (one 0-based "x,y,w,h" line a frame, 2 decimals, as sht_track writes a
video's) and, with --video-out, the frames with the box, its status and confidence drawn on.

    track_video.py INPUT --output boxes.txt [--init x,y,w,h] [--video-out out.avi]
                   [--set name=value ...] [--quiet]

INPUT: a video file, a folder of images (sorted by name), or an OTB-layout folder (img/ and
groundtruth_rect.txt). The first box: --init x,y,w,h (0-based top-left); else an OTB folder's
first ground-truth line (1-based, converted); else a box drawn on the first frame
(cv2.selectROI: needs a display). The last stdout line: frames=N tracking=N low_confidence=N
lost=N rejected=N ms_per_frame=X.
"""
import argparse
import os
import sys
import time

import cv2

from sht_tracker import Tracker

IMAGE_EXTENSIONS = (".jpg", ".jpeg", ".png", ".bmp", ".ppm", ".pgm", ".tif", ".tiff")
STATUS_COLOURS = {"tracking": (0, 200, 0), "low_confidence": (0, 200, 255),
                  "lost": (0, 0, 255), "no_target": (128, 128, 128)}


def frames_of(path):
    """Yields the frames of a video file or an image folder (img/ inside an OTB folder)."""
    if os.path.isdir(path):
        folder = os.path.join(path, "img") if os.path.isdir(os.path.join(path, "img")) else path
        names = sorted(n for n in os.listdir(folder) if n.lower().endswith(IMAGE_EXTENSIONS))
        if not names:
            raise SystemExit("track_video.py: no images in %s" % folder)
        for name in names:
            # As sht_track reads a sequence: grey images stay grey, 16-bit stay 16-bit.
            yield cv2.imread(os.path.join(folder, name), cv2.IMREAD_UNCHANGED)
        return
    capture = cv2.VideoCapture(path)
    if not capture.isOpened():
        raise SystemExit("track_video.py: cannot open video '%s'" % path)
    while True:
        ok, frame = capture.read()
        if not ok:
            break
        yield frame


def parse_box(text):
    values = [float(v) for v in text.replace(" ", "").split(",")]
    if len(values) != 4:
        raise ValueError(text)
    return tuple(values)


def first_box(args, frame):
    """The init box, 0-based: --init, an OTB folder's first ground-truth line, or a drawn one."""
    if args.init:
        try:
            return parse_box(args.init)
        except ValueError:
            raise SystemExit("track_video.py: --init '%s' is not x,y,w,h" % args.init)
    truth = os.path.join(args.input, "groundtruth_rect.txt")
    if os.path.isdir(args.input) and os.path.isfile(truth):
        with open(truth) as f:
            x, y, w, h = parse_box(f.readline().replace("\t", ","))
        return (x - 1.0, y - 1.0, w, h)  # OTB boxes are 1-based
    box = cv2.selectROI("track_video.py: draw the target, then Enter", frame, False)
    cv2.destroyAllWindows()
    if box[2] <= 0 or box[3] <= 0:
        raise SystemExit("track_video.py: no box drawn (or give --init x,y,w,h)")
    return tuple(float(v) for v in box)


def parse_params(assignments):
    """--set name=value pairs as the dict Tracker takes (the core parses and checks the text)."""
    params = {}
    for a in assignments:
        name, sep, value = a.partition("=")
        if not sep:
            raise SystemExit("track_video.py: --set '%s' is not name=value" % a)
        params[name.strip()] = value.strip()
    return params


def draw(frame, result):
    """The frame as BGR with the affine box, the status and the confidence drawn on it."""
    view = frame
    if view.dtype != "uint8":
        view = (view / 257).astype("uint8")
    if view.ndim == 2 or view.shape[2] == 1:
        view = cv2.cvtColor(view, cv2.COLOR_GRAY2BGR)
    elif view.shape[2] == 4:
        view = cv2.cvtColor(view, cv2.COLOR_BGRA2BGR)
    else:
        view = view.copy()
    colour = STATUS_COLOURS.get(result.status, (255, 255, 255))
    if result.ok and result.status != "no_target":
        corners = result.corners.round().astype("int32").reshape(-1, 1, 2)
        cv2.polylines(view, [corners], True, colour, 2)
    label = "%s %.2f" % (result.status, result.confidence) if result.ok else "rejected"
    cv2.putText(view, label, (8, 20), cv2.FONT_HERSHEY_SIMPLEX, 0.6, colour, 2)
    return view


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("input", help="video file, image folder or OTB-layout folder")
    parser.add_argument("--output", required=True, help="boxes, one 0-based x,y,w,h a frame")
    parser.add_argument("--init", help="first box x,y,w,h, 0-based top-left")
    parser.add_argument("--video-out", help="annotated video (MJPG .avi)")
    parser.add_argument("--fps", type=float, default=25.0, help="frame rate of --video-out")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        help="a parameter (sht_track --list-params), repeatable")
    parser.add_argument("--quiet", action="store_true")
    args = parser.parse_args()

    cv2.setNumThreads(0)  # one OpenCV thread, as sht_track and the node
    try:
        tracker = Tracker(parse_params(args.set))
    except ValueError as e:
        raise SystemExit("track_video.py: %s" % e)
    counts = {"tracking": 0, "low_confidence": 0, "lost": 0, "no_target": 0, "rejected": 0}
    writer, boxes, elapsed = None, [], 0.0
    for index, frame in enumerate(frames_of(args.input)):
        start = time.perf_counter()
        if index == 0:
            if frame is None:
                raise SystemExit("track_video.py: cannot read the first frame")
            result = tracker.init(frame, first_box(args, frame))
            if not result.ok:
                raise SystemExit("track_video.py: init failed: " + result.error)
        else:
            result = tracker.update(frame)
        elapsed += time.perf_counter() - start
        if result.ok:
            counts[result.status] += 1
            boxes.append(result.box)
        else:
            counts["rejected"] += 1
            boxes.append(boxes[-1])  # the last box stands for a rejected frame
            if not args.quiet:
                print("frame %d: %s" % (index + 1, result.error), file=sys.stderr)
        if args.video_out and frame is not None:
            view = draw(frame, result)
            if writer is None:
                height, width = view.shape[:2]
                writer = cv2.VideoWriter(args.video_out, cv2.VideoWriter_fourcc(*"MJPG"),
                                         args.fps, (width, height))
                if not writer.isOpened():
                    raise SystemExit("track_video.py: cannot write video '%s'" % args.video_out)
            writer.write(view)
    if writer is not None:
        writer.release()
    if not boxes:
        raise SystemExit("track_video.py: no frames read from %s" % args.input)
    with open(args.output, "w") as out:
        for x, y, w, h in boxes:
            out.write("%.2f,%.2f,%.2f,%.2f\n" % (x, y, w, h))
    print("frames=%d tracking=%d low_confidence=%d lost=%d rejected=%d ms_per_frame=%.2f" %
          (len(boxes), counts["tracking"], counts["low_confidence"], counts["lost"],
           counts["rejected"], 1000.0 * elapsed / len(boxes)))


if __name__ == "__main__":
    main()
