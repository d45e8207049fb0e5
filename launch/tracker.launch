<launch>
  <!-- The SHT tracker in a nodelet manager of its own:
         roslaunch sht_tracker tracker.launch image:=/camera/image_raw
       then publish a geometry_msgs/PolygonStamped on /sht_tracker/init (2 points: opposite box
       corners) or a sensor_msgs/RegionOfInterest on /sht_tracker/init_roi; results arrive on
       /sht_tracker/track (sht_tracker/TrackedObject).
         select:=true  draw the box on the latest frame (scripts/select_target.py)
         view:=true    show ~debug/overlay (image_view) -->
  <arg name="name" default="sht_tracker" doc="node name: topics are ~init, ~track, ... below it"/>
  <arg name="manager" default="$(arg name)_manager" doc="name of the manager started here"/>
  <arg name="image" default="/camera/image_raw"
       doc="image topic (sensor_msgs/Image); with compressed:=true its /compressed sub-topic"/>
  <arg name="compressed" default="false"
       doc="true: subscribe to IMAGE/compressed (sensor_msgs/CompressedImage, JPEG or PNG)"/>
  <arg name="params_file" default="$(find sht_tracker)/config/default.yaml"
       doc="start-up values of the tracker parameters (flat name: value, see cfg/Tracker.cfg)"/>
  <arg name="debug" default="true"
       doc="advertise ~debug/overlay, ~debug/saliency, ~debug/superpixels (computed only while subscribed)"/>
  <arg name="frame_buffer_size" default="10" doc="frames kept for inits stamped in the past"/>
  <arg name="init_box" default=""
       doc="start-up init [x, y, w, h] (0-based top-left, pixels) for the first frame; '' = none"/>
  <arg name="image_transport" default="raw"
       doc="image_transport's transport hint for IMAGE (raw; others need their plugin installed: Debian packages none)"/>
  <arg name="select" default="false"
       doc="true: open a window on the latest frame to drag the target's box (sent as the init)"/>
  <arg name="select_pause_service" default=""
       doc="std_srvs/SetBool service the selection window pauses playback with (rosbag play's /player/pause_playback)"/>
  <arg name="view" default="false" doc="true: show ~debug/overlay in image_view (needs debug:=true)"/>

  <!-- The tracker runs on a thread of its own; two callback threads serve the subscriptions. -->
  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen">
    <param name="num_worker_threads" value="2"/>
  </node>
  <include file="$(find sht_tracker)/launch/tracker_nodelet.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="name" value="$(arg name)"/>
    <arg name="image" value="$(arg image)"/>
    <arg name="compressed" value="$(arg compressed)"/>
    <arg name="params_file" value="$(arg params_file)"/>
    <arg name="debug" value="$(arg debug)"/>
    <arg name="frame_buffer_size" value="$(arg frame_buffer_size)"/>
    <arg name="image_transport" value="$(arg image_transport)"/>
    <arg name="init_box" value="$(arg init_box)"/>
  </include>

  <node if="$(arg select)" pkg="sht_tracker" type="select_target.py" name="$(arg name)_select"
        output="screen">
    <remap from="image" to="$(arg image)"/>
    <param name="compressed" value="$(arg compressed)"/>
    <param name="init_topic" value="$(arg name)/init"/>
    <param name="pause_service" value="$(arg select_pause_service)"/>
  </node>
  <node if="$(arg view)" pkg="image_view" type="image_view" name="$(arg name)_view">
    <remap from="image" to="$(arg name)/debug/overlay"/>
    <param name="autosize" value="true"/>
  </node>
</launch>
