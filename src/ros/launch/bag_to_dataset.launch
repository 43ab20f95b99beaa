<!-- A recorded session's bag (sim.launch record:=true, or a real dVRK's of the same topics) into a
     sarpd dataset for `sarpd replay` (docs/ros.md, docs/datasets.md):
       roslaunch sarpd bag_to_dataset.launch bag:=/path/session.bag out:=/path/dataset
     sarpd_bag_to_dataset reads the bag in order with rosbag's C++ API (no playing, no frame lost
     for want of time, the same dataset every time) and ends the launch when it is done. The world
     is the simulated one of `seed` (what its console knew); for a real dVRK give it dvrk.launch's
     console parameters instead (arms, camera files, hand-eyes). -->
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

  <node pkg="sarpd" type="sarpd_bag_to_dataset" name="sarpd_bag_to_dataset" output="screen"
        required="true">
    <param name="bag" value="$(arg bag)"/>
    <param name="scenario" value="peg-transfer"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="image_width" value="$(arg image_width)"/>
    <param name="image_height" value="$(arg image_height)"/>
    <param name="rig" value="$(arg rig)"/>
    <param name="out" value="$(arg out)"/>
    <param name="recorded_delay_s" value="$(arg recorded_delay)"/>
    <param name="image_format" value="$(arg image_format)"/>
  </node>
</launch>
