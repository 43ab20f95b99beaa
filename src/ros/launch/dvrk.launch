<!-- sarpd on a real dVRK (docs/real-dvrk.md, docs/ros.md). The dVRK console
     (sawIntuitiveResearchKit) runs the arms and publishes the CRTK topics; its own teleoperation
     must be off: sarpd_console maps the masters to the arms itself, through the delay.
       roslaunch sarpd dvrk.launch handeye_psm1:=/path/PSM1-handeye.yaml \
                 left_camera_info:=/path/left.yaml right_camera_info:=/path/right.yaml
     delay:=0 (no artificial delay: the network's own) talks to the arms directly. -->
<launch>
  <arg name="delay" default="1.0" doc="round trip d (s) added by the relays; 0: none"/>
  <arg name="rig" default="jhu_daVinci" doc="the video topics are /RIG/left/image_raw ..."/>
  <arg name="arm_model" default="PSM-Classic" doc="PSM-Classic or PSM-Si"/>
  <arg name="tool_model" default="LND400006" doc="LND400006 (Classic) or LND420006 (Si)"/>
  <arg name="left_camera_info" doc="camera_calibration's left.yaml"/>
  <arg name="right_camera_info" doc="camera_calibration's right.yaml"/>
  <arg name="handeye_psm1"
       doc="sarpd calibrate handeye's YAML for PSM1, or dvrk_camera_registration's -open-cv.json"/>
  <arg name="handeye_psm2" doc="... for PSM2"/>
  <arg name="tracker" default="internal" doc="internal, external (sarpd_tracker), off"/>
  <arg name="windows" default="false" doc="true: the two eyes in two windows (needs a display)"/>
  <arg name="left_monitor" default="" doc="the left eye's monitor: an index or its name (DP-1)"/>
  <arg name="right_monitor" default="" doc="the right eye's monitor"/>
  <arg name="fullscreen" default="false" doc="true: each eye fills its monitor"/>
  <arg name="relayed" value="$(eval float(arg('delay')) > 0.0)"/>

  <group if="$(arg relayed)">
    <node pkg="sarpd" type="sarpd_delay" name="sarpd_delay_feedback" output="screen">
      <param name="delay_s" value="$(eval float(arg('delay')) / 2.0)"/>
      <param name="out_ns" value="/sarpd/delayed"/>
      <rosparam param="topics" subst_value="true">
        [PSM1/measured_js, PSM1/setpoint_js, PSM1/jaw/measured_js, PSM1/measured_cp, PSM1/local/measured_cp,
         PSM1/operating_state,
         PSM2/measured_js, PSM2/setpoint_js, PSM2/jaw/measured_js, PSM2/measured_cp, PSM2/local/measured_cp,
         PSM2/operating_state,
         $(arg rig)/left/image_raw, $(arg rig)/right/image_raw]
      </rosparam>
    </node>
    <node pkg="sarpd" type="sarpd_delay" name="sarpd_delay_commands" output="screen">
      <param name="delay_s" value="$(eval float(arg('delay')) / 2.0)"/>
      <param name="in_ns" value="/sarpd/command"/>
      <rosparam param="topics">[PSM1/servo_cp, PSM1/jaw/servo_jp, PSM2/servo_cp, PSM2/jaw/servo_jp]</rosparam>
    </node>
  </group>

  <node pkg="sarpd" type="sarpd_console" name="sarpd_console" output="screen" required="true">
    <rosparam param="arms">[PSM1, PSM2]</rosparam>
    <param name="arm_models" value="$(arg arm_model)"/>
    <param name="tool_models" value="$(arg tool_model)"/>
    <param name="left_camera_info" value="$(arg left_camera_info)"/>
    <param name="right_camera_info" value="$(arg right_camera_info)"/>
    <rosparam param="handeye_files" subst_value="true">[$(arg handeye_psm1), $(arg handeye_psm2)]</rosparam>
    <param name="delay_s" value="$(arg delay)"/>
    <param name="rig" value="$(arg rig)"/>
    <param name="tracker" value="$(arg tracker)"/>
    <param name="windows" value="$(arg windows)"/>
    <param name="left_monitor" value="$(arg left_monitor)"/>
    <param name="right_monitor" value="$(arg right_monitor)"/>
    <param name="fullscreen" value="$(arg fullscreen)"/>
    <param name="feedback_ns" value="/sarpd/delayed" if="$(arg relayed)"/>
    <param name="command_ns" value="/sarpd/command" if="$(arg relayed)"/>
  </node>
</launch>
