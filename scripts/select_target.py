#!/usr/bin/python3
"""Draw the target's box on the latest camera frame and send it to the tracker as its init.

    rosrun sht_tracker select_target.py image:=/camera/image_raw
    rosrun sht_tracker select_target.py image:=/camera/image_raw _compressed:=true

Waits for a frame on `image` (sensor_msgs/Image, or with ~compressed the CompressedImage on
`image`/compressed), shows the newest one in an OpenCV window (drag a box with the left button,
then Enter or Space; Esc, c or closing the window cancels), and publishes the box as a 2-point
geometry_msgs/PolygonStamped (opposite corners, pixels) on ~init_topic with that frame's header
(frame_id included): the tracker applies a stamped init to
the buffered frame with that stamp and re-tracks the newer ones, so the box lands on the frame it
was drawn on (if that frame is still among the tracker's ~frame_buffer_size newest).

Private parameters:
  ~compressed      bool, false: read <image>/compressed instead of <image>
  ~init_topic      default /sht_tracker/init
  ~timeout         seconds to wait for a frame and for the tracker's init subscription (10)
  ~max_width, ~max_height   the frame is shown scaled down to fit (1600 x 900); the box is sent
                   in the frame's own pixels
  ~pause_service   std_srvs/SetBool service to call with true while the box is drawn and with
                   false after (e.g. /player/pause_playback of rosbag play: the frame drawn on
                   stays the newest); '' = none
  ~window_title    default "select target"

Exit status: 0 when an init was sent or the selection was cancelled (nothing sent), 1 when no
frame arrived, the frame could not be read, or nobody subscribed to the init topic.
"""
import sys
import threading
import time

import cv2
import numpy as np
import rospy
from cv_bridge import CvBridge, CvBridgeError
from geometry_msgs.msg import Point32, PolygonStamped
from sensor_msgs.msg import CompressedImage, Image
from std_srvs.srv import SetBool


class LatestFrame(object):
    """Keeps the newest image message of a topic."""

    def __init__(self, topic, compressed):
        self._cond = threading.Condition()
        self.msg = None
        if compressed:
            self.topic = topic + "/compressed"
            self._sub = rospy.Subscriber(self.topic, CompressedImage, self._on_msg, queue_size=1,
                                         buff_size=2 ** 24)
        else:
            self.topic = topic
            self._sub = rospy.Subscriber(topic, Image, self._on_msg, queue_size=1,
                                         buff_size=2 ** 24)

    def _on_msg(self, msg):
        with self._cond:
            self.msg = msg
            self._cond.notify_all()

    def wait(self, timeout):
        """The newest message, or None after `timeout` wall-clock seconds (sim time may stand
        still while a bag is paused, so no rospy clock here)."""
        deadline = time.time() + timeout
        with self._cond:
            while self.msg is None and not rospy.is_shutdown():
                left = deadline - time.time()
                if left <= 0:
                    break
                self._cond.wait(min(left, 0.1))
            return self.msg

    def close(self):
        self._sub.unregister()


def to_bgr(msg):
    """The frame as an 8-bit BGR image for display, or raises ValueError saying why not."""
    if isinstance(msg, CompressedImage):
        image = cv2.imdecode(np.frombuffer(msg.data, np.uint8), cv2.IMREAD_UNCHANGED)
        if image is None:
            raise ValueError("compressed frame (%d bytes, format '%s') is not JPEG or PNG" %
                             (len(msg.data), msg.format))
    else:
        try:
            image = CvBridge().imgmsg_to_cv2(msg, "passthrough")
        except CvBridgeError as e:
            raise ValueError("frame (encoding '%s') cannot be read: %s" % (msg.encoding, e))
        if msg.encoding.startswith("rgb"):
            image = cv2.cvtColor(image, cv2.COLOR_RGBA2BGRA if image.ndim == 3 and
                                 image.shape[2] == 4 else cv2.COLOR_RGB2BGR)
    if image.size == 0:
        raise ValueError("empty frame")
    if image.dtype != np.uint8:
        # 16-bit or float: stretched to 8 bits for display only.
        image = cv2.normalize(image.astype(np.float64), None, 0, 255, cv2.NORM_MINMAX)
        image = image.astype(np.uint8)
    if image.ndim == 2:
        image = cv2.cvtColor(image, cv2.COLOR_GRAY2BGR)
    elif image.shape[2] == 4:
        image = cv2.cvtColor(image, cv2.COLOR_BGRA2BGR)
    elif image.shape[2] != 3:
        raise ValueError("frame has %d channels" % image.shape[2])
    return image


class BoxSelector(object):
    """Mouse state of the selection window: the box dragged with the left button."""

    def __init__(self, width, height):
        self.size = (width, height)
        self.start = self.end = None
        self.dragging = False

    def on_mouse(self, event, x, y, flags, param):
        x = min(max(x, 0), self.size[0])
        y = min(max(y, 0), self.size[1])
        if event == cv2.EVENT_LBUTTONDOWN:
            self.start = self.end = (x, y)
            self.dragging = True
        elif event == cv2.EVENT_MOUSEMOVE and self.dragging:
            self.end = (x, y)
        elif event == cv2.EVENT_LBUTTONUP and self.dragging:
            self.end = (x, y)
            self.dragging = False

    def box(self):
        """(x, y, w, h) of the dragged box, whichever corner it was dragged from."""
        if self.start is None:
            return None
        (x0, x1), (y0, y1) = sorted((self.start[0], self.end[0])), \
            sorted((self.start[1], self.end[1]))
        return (x0, y0, x1 - x0, y1 - y0)


def select_box(image, title, max_width, max_height):
    """The box the user drags, (x, y, w, h) in the image's pixels, or None when cancelled.

    OpenCV's own selector (cv2.selectROI) is not used: in Debian's OpenCV 4.6 its Esc confirms
    the box instead of cancelling. This loop keeps its gestures (drag, Enter or Space to confirm,
    c to cancel) and makes Esc and closing the window cancel."""
    scale = min(1.0, float(max_width) / image.shape[1], float(max_height) / image.shape[0])
    shown = image if scale == 1.0 else cv2.resize(image, None, fx=scale, fy=scale,
                                                  interpolation=cv2.INTER_AREA)
    selector = BoxSelector(shown.shape[1], shown.shape[0])
    # GUI_NORMAL: no tool bar or status bar (Qt), so window pixels are image pixels.
    cv2.namedWindow(title, cv2.WINDOW_AUTOSIZE | cv2.WINDOW_GUI_NORMAL)
    cv2.setMouseCallback(title, selector.on_mouse)
    confirmed = False
    try:
        while not rospy.is_shutdown():
            canvas = shown.copy()
            box = selector.box()
            if box is not None:
                cv2.rectangle(canvas, (box[0], box[1]), (box[0] + box[2], box[1] + box[3]),
                              (0, 255, 255), 2)
            cv2.imshow(title, canvas)
            key = cv2.waitKey(30)
            if key in (13, 10, 32):  # Enter, Space
                confirmed = True
                break
            if key in (27, ord("c"), ord("C")):
                break
            if cv2.getWindowProperty(title, cv2.WND_PROP_VISIBLE) < 1:
                break  # closed by the user
    finally:
        cv2.destroyWindow(title)
        cv2.waitKey(1)  # lets the window close
    box = selector.box()
    if not confirmed or box is None or box[2] <= 0 or box[3] <= 0:
        return None
    return tuple(v / scale for v in box)


def init_message(box, header):
    msg = PolygonStamped()
    msg.header = header
    x, y, w, h = box
    msg.polygon.points = [Point32(x, y, 0.0), Point32(x + w, y + h, 0.0)]
    return msg


def set_paused(service, paused):
    if not service:
        return
    try:
        rospy.wait_for_service(service, 2.0)
        rospy.ServiceProxy(service, SetBool)(paused)
    except (rospy.ROSException, rospy.ServiceException) as e:
        rospy.logwarn("could not %s playback through %s: %s", "pause" if paused else "resume",
                      service, e)


def main():
    rospy.init_node("select_target", anonymous=True)
    compressed = bool(rospy.get_param("~compressed", False))
    init_topic = rospy.get_param("~init_topic", "/sht_tracker/init")
    timeout = float(rospy.get_param("~timeout", 10.0))
    pause_service = rospy.get_param("~pause_service", "")
    title = rospy.get_param("~window_title", "select target")
    max_width = int(rospy.get_param("~max_width", 1600))
    max_height = int(rospy.get_param("~max_height", 900))

    # Latched: a tracker that subscribes a moment later still gets the init.
    pub = rospy.Publisher(init_topic, PolygonStamped, queue_size=1, latch=True)
    frames = LatestFrame(rospy.resolve_name("image"), compressed)
    rospy.loginfo("waiting for a frame on %s", frames.topic)
    msg = frames.wait(timeout)
    if msg is None:
        rospy.logerr("no frame on %s within %g s: is the camera publishing (rostopic hz %s)? "
                     "For CompressedImage set _compressed:=true", frames.topic, timeout,
                     frames.topic)
        return 1
    set_paused(pause_service, True)
    try:
        msg = frames.msg  # the newest, now that playback (if any) is paused
        frames.close()
        try:
            image = to_bgr(msg)
        except ValueError as e:
            rospy.logerr("cannot show the frame from %s: %s", frames.topic, e)
            return 1
        rospy.loginfo("drag the target's box on frame %.6f, then Enter or Space (Esc or c: "
                      "cancel)", msg.header.stamp.to_sec())
        box = select_box(image, title, max_width, max_height)
        if box is None:
            rospy.loginfo("selection cancelled: no init sent")
            return 0
        init = init_message(box, msg.header)
        deadline = time.time() + timeout
        while pub.get_num_connections() == 0 and time.time() < deadline and \
                not rospy.is_shutdown():
            time.sleep(0.05)
        if pub.get_num_connections() == 0:
            rospy.logerr("nobody subscribes to %s within %g s: is the tracker running?",
                         rospy.resolve_name(init_topic), timeout)
            return 1
        pub.publish(init)
        rospy.loginfo("init sent on %s: box x=%.1f y=%.1f w=%.1f h=%.1f, stamp %.6f",
                      rospy.resolve_name(init_topic), box[0], box[1], box[2], box[3],
                      msg.header.stamp.to_sec())
        time.sleep(0.5)  # the latched message reaches the subscriber before we exit
        return 0
    finally:
        set_paused(pause_service, False)


if __name__ == "__main__":
    sys.exit(main())
