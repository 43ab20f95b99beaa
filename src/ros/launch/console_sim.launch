<!-- The console of the simulated stack (docs/ros.md): sarpd_console on the delayed topics of
     sim_robot.launch, knowing the simulated world's calibration (not its truth). -->
<launch>
  <arg name="delay" default="1.0" doc="round trip d (s), for the HUD"/>
  <arg name="seed" default="1" doc="must be sim_robot.launch's: the same calibrated world"/>
  <arg name="rig" default="endoscope"/>
  <arg name="tracker" default="internal"
       doc="internal: the console tracks; external: sarpd_tracker's hand-eyes; off: the calibration"/>
  <arg name="prediction" default="true"/>
  <arg name="predictor" default="setpoint"/>
  <arg name="windows" default="false" doc="true: the two eyes in two windows (needs a display)"/>
  <arg name="image_width" default="0"/>
  <arg name="image_height" default="0"/>

  <node pkg="sarpd" type="sarpd_console" name="sarpd_console" output="screen" required="true">
    <param name="scenario" value="peg-transfer"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="image_width" value="$(arg image_width)"/>
    <param name="image_height" value="$(arg image_height)"/>
    <param name="delay_s" value="$(arg delay)"/>
    <param name="rig" value="$(arg rig)"/>
    <param name="tracker" value="$(arg tracker)"/>
    <param name="prediction" value="$(arg prediction)"/>
    <param name="predictor" value="$(arg predictor)"/>
    <param name="windows" value="$(arg windows)"/>
    <param name="feedback_ns" value="/sarpd/delayed"/>
    <param name="command_ns" value="/sarpd/command"/>
  </node>
</launch>
