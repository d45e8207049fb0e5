#!/usr/bin/python3
"""Records an image sequence as a ROS bag the tracker nodelet can play.

    make_bag.py --sequence OTB_DIR --output FILE.bag [options]
    make_bag.py --video FILE --output FILE.bag [--groundtruth FILE] [options]

An OTB folder (img/NNNN.jpg + groundtruth_rect.txt) keeps its JPEG bytes as they are, so the
bag decodes to exactly the pixels the sequence runner (sht_track) reads; a video's frames are
encoded as JPEG (--jpeg-quality). Topics:

  <topic>/compressed  sensor_msgs/CompressedImage (format "bgr8; jpeg compressed bgr8", as the
                      compressed image_transport writes it)
  <topic>             sensor_msgs/Image bgr8 or mono8, only with --raw (about 20x larger)
  /groundtruth        geometry_msgs/PolygonStamped, 2 points = opposite corners of the box in
                      0-based pixels, stamped like its frame (frames without a valid box: none)

Stamps are --start + i / --rate seconds (deterministic: the same input gives the same bag). The
ground truth is also written next to the bag as OUTPUT minus .bag plus _groundtruth.txt, in the
input's own convention (OTB: 1-based x,y,w,h), for scoring.
"""
import argparse
import glob
import math
import os
import sys

import cv2
import numpy as np
import rosbag
import rospy
from geometry_msgs.msg import Point32, PolygonStamped
from sensor_msgs.msg import CompressedImage, Image


def parse_boxes(path):
    """x,y,w,h per line (commas, tabs or spaces); unparsable lines give None (frames keep
    their numbers)."""
    boxes = []
    with open(path) as f:
        for line in f:
            parts = line.replace(",", " ").replace("\t", " ").split()
            try:
                box = [float(p) for p in parts[:4]]
                boxes.append(box if len(box) == 4 and all(math.isfinite(v) for v in box) else None)
            except ValueError:
                boxes.append(None)
    return boxes


def otb_frames(folder):
    frames = sorted(glob.glob(os.path.join(folder, "img", "*.jpg")) +
                    glob.glob(os.path.join(folder, "img", "*.png")))
    for path in frames:
        with open(path, "rb") as f:
            data = f.read()
        yield data, "png" if path.endswith(".png") else "jpeg"


def video_frames(path, quality):
    capture = cv2.VideoCapture(path)
    if not capture.isOpened():
        sys.exit("make_bag: cannot open video '%s'" % path)
    while True:
        ok, frame = capture.read()
        if not ok:
            break
        ok, data = cv2.imencode(".jpg", frame, [cv2.IMWRITE_JPEG_QUALITY, quality])
        if not ok:
            sys.exit("make_bag: JPEG encoding failed")
        yield data.tobytes(), "jpeg"


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--sequence", help="OTB folder (img/*.jpg, groundtruth_rect.txt)")
    source.add_argument("--video", help="video file (any format OpenCV reads)")
    parser.add_argument("--output", required=True, help="bag file to write")
    parser.add_argument("--groundtruth", help="ground-truth file (default: the OTB folder's)")
    parser.add_argument("--zero-based", action="store_true",
                        help="ground truth is 0-based (default: 1-based as OTB)")
    parser.add_argument("--topic", default="/camera/image_raw", help="base image topic")
    parser.add_argument("--frame-id", default="camera", help="header frame_id")
    parser.add_argument("--rate", type=float, default=10.0, help="frames per second of the stamps")
    parser.add_argument("--start", type=float, default=1600000000.0,
                        help="stamp of the first frame, seconds")
    parser.add_argument("--raw", action="store_true", help="also store sensor_msgs/Image frames")
    parser.add_argument("--max-frames", type=int, default=0, help="stop after N frames (0: all)")
    parser.add_argument("--jpeg-quality", type=int, default=90, help="JPEG quality for videos")
    args = parser.parse_args()
    if not args.rate > 0:
        sys.exit("make_bag: --rate %g must be positive" % args.rate)

    gt_path = args.groundtruth
    if gt_path is None and args.sequence:
        gt_path = os.path.join(args.sequence, "groundtruth_rect.txt")
    truth = parse_boxes(gt_path) if gt_path and os.path.exists(gt_path) else []
    offset = 0.0 if args.zero_based else 1.0
    frames = otb_frames(args.sequence) if args.sequence else video_frames(args.video,
                                                                          args.jpeg_quality)

    # Whole nanoseconds: start + i / rate without float rounding in the stamps.
    start_sec = int(math.floor(args.start))
    start_ns = int(round((args.start - start_sec) * 1e9))
    count = 0
    size = None
    with rosbag.Bag(args.output, "w") as bag:
        for i, (data, kind) in enumerate(frames):
            if args.max_frames and i >= args.max_frames:
                break
            stamp = rospy.Time(start_sec, 0) + rospy.Duration(
                0, start_ns + int(round(i * 1e9 / args.rate)))
            image = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_UNCHANGED)
            if image is None:
                sys.exit("make_bag: frame %d cannot be decoded" % (i + 1))
            if image.dtype != np.uint8:
                image = (image.astype(np.float64) / 257.0).round().astype(np.uint8)
            if image.ndim == 3 and image.shape[2] == 4:
                image = cv2.cvtColor(image, cv2.COLOR_BGRA2BGR)
            encoding = "mono8" if image.ndim == 2 else "bgr8"
            size = (image.shape[1], image.shape[0])

            msg = CompressedImage()
            msg.header.seq = i
            msg.header.stamp = stamp
            msg.header.frame_id = args.frame_id
            msg.format = "%s; %s compressed %s" % (encoding, kind, encoding)
            msg.data = data
            bag.write(args.topic + "/compressed", msg, stamp)
            if args.raw:
                raw = Image()
                raw.header = msg.header
                raw.height, raw.width = image.shape[:2]
                raw.encoding = encoding
                raw.step = image.strides[0]
                raw.data = image.tobytes()
                bag.write(args.topic, raw, stamp)
            if i < len(truth) and truth[i] is not None and truth[i][2] > 0 and truth[i][3] > 0:
                x, y, w, h = truth[i]
                gt = PolygonStamped()
                gt.header = msg.header
                gt.polygon.points = [Point32(x - offset, y - offset, 0.0),
                                     Point32(x - offset + w, y - offset + h, 0.0)]
                bag.write("/groundtruth", gt, stamp)
            count += 1
    if count == 0:
        os.remove(args.output)
        sys.exit("make_bag: no frames read")

    if truth:
        # The input's lines verbatim (same convention and digits), one per recorded frame.
        stem = args.output[:-4] if args.output.endswith(".bag") else args.output
        with open(gt_path) as src, open(stem + "_groundtruth.txt", "w") as f:
            for _, line in zip(range(count), src):
                f.write(line.rstrip("\r\n") + "\n")
    print("make_bag: wrote %d frames (%dx%d) at %g Hz to %s%s" % (
        count, size[0], size[1], args.rate, args.output,
        ", ground truth on /groundtruth" if truth else ""))


if __name__ == "__main__":
    main()
