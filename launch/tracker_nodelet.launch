<launch>
  <!-- Loads sht_tracker/TrackerNodelet into a running nodelet manager (e.g. the camera's, so
       that images pass without a copy). tracker.launch starts a manager of its own instead. -->
  <arg name="manager" doc="name of the running nodelet manager to load into"/>
  <arg name="name" default="sht_tracker" doc="node name: topics are ~init, ~track, ... below it"/>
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

  <node pkg="nodelet" type="nodelet" name="$(arg name)" output="screen"
        args="load sht_tracker/TrackerNodelet $(arg manager)">
    <remap from="image" to="$(arg image)"/>
    <rosparam command="load" file="$(arg params_file)"/>
    <param name="compressed" value="$(arg compressed)"/>
    <param name="debug_images" value="$(arg debug)"/>
    <param name="frame_buffer_size" value="$(arg frame_buffer_size)"/>
    <param name="image_transport" value="$(arg image_transport)"/>
    <rosparam if="$(eval init_box != '')" param="init_box" subst_value="true">$(arg init_box)</rosparam>
  </node>
</launch>
