<!-- The robot side of the simulated stack (docs/ros.md): sarpd_sim as the dVRK with its
     endoscope, and the delayed link, one relay each way. On a second host, run this one there
     (ROS_MASTER_URI, ROS_IP) and console_sim.launch at the console. -->
<launch>
  <arg name="delay" default="1.0" doc="round trip d (s): each direction delays d/2 (eq. 3)"/>
  <arg name="jitter" default="0.0" doc="extra delay per message, uniform in [0, jitter] (s)"/>
  <arg name="loss" default="0.0" doc="probability that a message is lost"/>
  <arg name="seed" default="1" doc="the scenario's seed (operator, hand-eye errors, noise)"/>
  <arg name="rig" default="endoscope"/>
  <arg name="frame_rate" default="30"/>
  <arg name="image_width" default="0" doc="0 x 0: the calibration's image size"/>
  <arg name="image_height" default="0"/>
  <arg name="sim" default="true" doc="false: the relays only (a test starts and kills the sim)"/>

  <node if="$(arg sim)" pkg="sarpd" type="sarpd_sim" name="sarpd_sim" output="screen">
    <param name="scenario" value="peg-transfer"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="delay_s" value="$(eval arg('delay') / 2.0)"/>
    <param name="frame_rate_hz" value="$(arg frame_rate)"/>
    <param name="rig" value="$(arg rig)"/>
    <param name="image_width" value="$(arg image_width)"/>
    <param name="image_height" value="$(arg image_height)"/>
  </node>

  <!-- robot -> console: joints, poses and video under /sarpd/delayed -->
  <node pkg="sarpd" type="sarpd_delay" name="sarpd_delay_feedback" output="screen">
    <param name="delay_s" value="$(eval arg('delay') / 2.0)"/>
    <param name="jitter_s" value="$(arg jitter)"/>
    <param name="loss_probability" value="$(arg loss)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="in_ns" value=""/>
    <param name="out_ns" value="/sarpd/delayed"/>
    <rosparam param="topics" subst_value="true">
      [PSM1/measured_js, PSM1/setpoint_js, PSM1/jaw/measured_js, PSM1/measured_cp, PSM1/local/measured_cp,
       PSM1/setpoint_cp, PSM1/operating_state,
       PSM2/measured_js, PSM2/setpoint_js, PSM2/jaw/measured_js, PSM2/measured_cp, PSM2/local/measured_cp,
       PSM2/setpoint_cp, PSM2/operating_state,
       $(arg rig)/left/image_raw, $(arg rig)/right/image_raw,
       $(arg rig)/left/camera_info, $(arg rig)/right/camera_info]
    </rosparam>
  </node>

  <!-- console -> robot: the commands, from /sarpd/command -->
  <node pkg="sarpd" type="sarpd_delay" name="sarpd_delay_commands" output="screen">
    <param name="delay_s" value="$(eval arg('delay') / 2.0)"/>
    <param name="jitter_s" value="$(arg jitter)"/>
    <param name="loss_probability" value="$(arg loss)"/>
    <param name="seed" value="$(eval int(arg('seed')) + 1)"/>
    <param name="in_ns" value="/sarpd/command"/>
    <param name="out_ns" value=""/>
    <rosparam param="topics">
      [PSM1/servo_cp, PSM1/jaw/servo_jp, PSM2/servo_cp, PSM2/jaw/servo_jp]
    </rosparam>
  </node>
</launch>
