<!-- The whole simulated stack on one machine (docs/ros.md): roslaunch sarpd sim.launch
     The AR display is on /sarpd/left/image_ar and /sarpd/right/image_ar. record:=true writes the
     session to a bag: what the robot side and the masters published, undelayed, and what the
     console made of it (hand-eyes, status), not the AR images nor the relays' copies; replay.launch
     plays it back through the relays to a console, with any delay. -->
<launch>
  <arg name="delay" default="1.0"/>
  <arg name="seed" default="1"/>
  <arg name="rig" default="endoscope"/>
  <arg name="tracker" default="internal" doc="internal, external (sarpd_tracker), off"/>
  <arg name="windows" default="false" doc="true: the two eyes in two windows (needs a display)"/>
  <arg name="image_width" default="0"/>
  <arg name="image_height" default="0"/>
  <arg name="record" default="false"/>
  <arg name="bag" default="sarpd-session.bag" doc="relative to ROS_HOME (~/.ros)"/>

  <include file="$(find sarpd)/launch/sim_robot.launch">
    <arg name="delay" value="$(arg delay)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="rig" value="$(arg rig)"/>
    <arg name="image_width" value="$(arg image_width)"/>
    <arg name="image_height" value="$(arg image_height)"/>
  </include>
  <include file="$(find sarpd)/launch/console_sim.launch">
    <arg name="delay" value="$(arg delay)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="rig" value="$(arg rig)"/>
    <arg name="tracker" value="$(arg tracker)"/>
    <arg name="windows" value="$(arg windows)"/>
    <arg name="image_width" value="$(arg image_width)"/>
    <arg name="image_height" value="$(arg image_height)"/>
  </include>
  <include if="$(eval arg('tracker') == 'external')" file="$(find sarpd)/launch/tracker_sim.launch">
    <arg name="seed" value="$(arg seed)"/>
    <arg name="rig" value="$(arg rig)"/>
    <arg name="image_width" value="$(arg image_width)"/>
    <arg name="image_height" value="$(arg image_height)"/>
  </include>
  <node if="$(arg record)" pkg="rosbag" type="record" name="sarpd_record"
        args="-O $(arg bag) -a -x '/sarpd/(left|right)/image_ar|/sarpd/delayed/.*|/sarpd/command/.*'"/>
</launch>
