<!-- A recorded session's bag (sim.launch record:=true, or a real dVRK's of the same topics) into a
     sarpd dataset for `sarpd replay` (docs/ros.md, docs/datasets.md):
       roslaunch sarpd bag_to_dataset.launch bag:=/path/session.bag out:=/path/dataset
     rosbag plays the robot side and the commands that reached the robot into
     sarpd_record_dataset, which writes the dataset when the bag ends. The world is the simulated
     one of `seed` (what its console knew); for a real dVRK run sarpd_record_dataset with
     dvrk.launch's console parameters instead. -->
<launch>
  <arg name="bag" doc="the session's bag"/>
  <arg name="out" doc="the dataset folder to write (must not exist, or be empty)"/>
  <arg name="recorded_delay" default="0.5"
       doc="the recorded session's one-way delay (sim.launch's delay / 2; 0 without relays)"/>
  <arg name="seed" default="1" doc="the recording's: the same calibrated world"/>
  <arg name="rig" default="endoscope"/>
  <arg name="image_width" default="0" doc="the recording's image size"/>
  <arg name="image_height" default="0"/>
  <arg name="image_format" default="png" doc="png (lossless) or jpg"/>
  <arg name="rate" default="1.0" doc="rosbag play's speed factor"/>

  <node pkg="sarpd" type="sarpd_record_dataset" name="sarpd_record_dataset" output="screen">
    <param name="scenario" value="peg-transfer"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="image_width" value="$(arg image_width)"/>
    <param name="image_height" value="$(arg image_height)"/>
    <param name="rig" value="$(arg rig)"/>
    <param name="out" value="$(arg out)"/>
    <param name="recorded_delay_s" value="$(arg recorded_delay)"/>
    <param name="image_format" value="$(arg image_format)"/>
  </node>
  <!-- The end of the bag ends the launch (required), which stops the recorder: it then writes. -->
  <node pkg="rosbag" type="play" name="sarpd_play" required="true"
        args="--delay 3 --rate $(arg rate) $(arg bag) --topics
              /PSM1/measured_js /PSM1/jaw/measured_js /PSM1/servo_cp /PSM1/jaw/servo_jp
              /PSM2/measured_js /PSM2/jaw/measured_js /PSM2/servo_cp /PSM2/jaw/servo_jp
              /$(arg rig)/left/image_raw /$(arg rig)/right/image_raw"/>
</launch>
