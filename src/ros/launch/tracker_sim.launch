<!-- sarpd_tracker on the simulated stack's delayed topics (docs/ros.md): tracking on a machine of
     its own; the console draws with its hand-eyes when started with tracker:=external. -->
<launch>
  <arg name="seed" default="1" doc="must be sim_robot.launch's: the same calibrated world"/>
  <arg name="rig" default="endoscope"/>
  <arg name="image_width" default="0"/>
  <arg name="image_height" default="0"/>
  <node pkg="sarpd" type="sarpd_tracker" name="sarpd_tracker" output="screen">
    <param name="scenario" value="peg-transfer"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="image_width" value="$(arg image_width)"/>
    <param name="image_height" value="$(arg image_height)"/>
    <param name="rig" value="$(arg rig)"/>
    <param name="feedback_ns" value="/sarpd/delayed"/>
  </node>
</launch>
