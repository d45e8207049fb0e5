<launch>
  <!-- Plays the bundled bag (OTB Bird2, CompressedImage) frame by frame through the tracker
       (bag_player.py), initialised from the bag's first ground-truth box, and records the output:
         OUT_DIR/tracks.bag  the ~track and ~polygon topics (rosbag record)
         OUT_DIR/track.avi   the nodelet's ~debug/overlay (image_view's video_recorder)
         OUT_DIR/timing.txt  the player's timing and counter line
       Ends when the bag is done. scripts/demo.sh runs it and scores the recorded track with
       sht_score. -->
  <arg name="bag" default="$(find sht_tracker)/test/data/bags/bird2.bag"/>
  <arg name="out_dir" default="/tmp" doc="existing folder for the outputs"/>
  <arg name="mode" default="compressed" doc="compressed or raw (the player decodes the JPEGs)"/>
  <arg name="params_file" default="$(find sht_tracker)/config/default.yaml"/>
  <arg name="wait" default="true"
       doc="true: each frame waits for its track (every frame tracked); false: play at rate Hz"/>
  <arg name="rate" default="10"/>

  <include file="$(find sht_tracker)/launch/tracker.launch">
    <arg name="image" value="/camera/image_raw"/>
    <arg name="compressed" value="$(eval mode == 'compressed')"/>
    <arg name="params_file" value="$(arg params_file)"/>
  </include>

  <node pkg="rosbag" type="record" name="recorder" output="log"
        args="-O $(arg out_dir)/tracks.bag /sht_tracker/track /sht_tracker/polygon"/>
  <node pkg="image_view" type="video_recorder" name="video_recorder" output="log">
    <remap from="image" to="/sht_tracker/debug/overlay"/>
    <param name="filename" value="$(arg out_dir)/track.avi"/>
    <param name="fps" value="$(arg rate)"/>
    <param name="codec" value="MJPG"/>
  </node>

  <node pkg="sht_tracker" type="bag_player.py" name="player" output="screen" required="true">
    <param name="bag" value="$(arg bag)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="wait" value="$(arg wait)"/>
    <param name="rate" value="$(arg rate)"/>
    <param name="output_summary" value="$(arg out_dir)/timing.txt"/>
    <rosparam param="wait_for_subscribers">["/recorder", "/video_recorder"]</rosparam>
  </node>
</launch>
