<launch>
  <!-- Replays a bag the ordinary ROS way through the tracker: rosbag play with clock at RATE
       times real time, every node on the bag's clock (/use_sim_time).
         roslaunch sht_tracker play_bag.launch bag:=/path/to.bag image:=/camera/image_raw
         roslaunch sht_tracker play_bag.launch select:=true    # drag the box on the first frame
       Init: init_box:="[x, y, w, h]" (applied to the bag's first frame), select:=true (the window
       pauses the bag while the box is drawn), or a stamped PolygonStamped on /sht_tracker/init
       from anywhere (applied to the buffered frame with its stamp). Frames the tracker cannot keep up with are dropped and counted (frames_dropped). -->
  <arg name="bag" default="$(find sht_tracker)/test/data/bags/bird2.bag"/>
  <arg name="image" default="/camera/image_raw" doc="the bag's image topic (base name)"/>
  <arg name="compressed" default="true"
       doc="true: the bag holds IMAGE/compressed (sensor_msgs/CompressedImage), as make_bag.py records"/>
  <arg name="rate" default="1" doc="playback speed factor (rosbag play -r)"/>
  <arg name="delay" default="2"
       doc="seconds rosbag play waits after advertising, so that the tracker is subscribed (rosbag play -d)"/>
  <arg name="start_paused" default="false"
       doc="true: start paused; resume with rosservice call /player/pause_playback false"/>
  <arg name="exit_at_end" default="true" doc="true: everything stops when the bag ends"/>
  <arg name="params_file" default="$(find sht_tracker)/config/default.yaml"/>
  <arg name="select" default="false"/>
  <arg name="view" default="false"/>
  <arg name="frame_buffer_size" default="10"/>
  <arg name="init_box" default=""
       doc="[x, y, w, h] (0-based, pixels) applied to the bag's first frame, e.g. [81, 217, 69, 73] for the bundled one"/>

  <arg name="pause_flag" value="$(eval '--pause' if start_paused else '')"/>

  <param name="/use_sim_time" value="true"/>

  <include file="$(find sht_tracker)/launch/tracker.launch">
    <arg name="image" value="$(arg image)"/>
    <arg name="compressed" value="$(arg compressed)"/>
    <arg name="params_file" value="$(arg params_file)"/>
    <arg name="select" value="$(arg select)"/>
    <arg name="select_pause_service" value="/player/pause_playback"/>
    <arg name="view" value="$(arg view)"/>
    <arg name="frame_buffer_size" value="$(arg frame_buffer_size)"/>
    <arg name="init_box" value="$(arg init_box)"/>
  </include>

  <node pkg="rosbag" type="play" name="player" output="screen" required="$(arg exit_at_end)"
        args="--clock -r $(arg rate) -d $(arg delay) $(arg pause_flag) $(arg bag)"/>
</launch>
