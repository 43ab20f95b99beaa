<!-- A recorded session (sim.launch record:=true, or a real dVRK's bag of the same topics) played
     back to a console through the relays (docs/ros.md):
       roslaunch sarpd replay.launch bag:=/path/session.bag delay:=1.0
     The console follows the recorded masters and draws over the recorded robot side, delayed by
     `delay` (any: the bag holds the robot side undelayed). Its commands go nowhere: the robot in
     the bag already moved. -->
<launch>
  <arg name="bag" doc="the session's bag"/>
  <arg name="delay" default="1.0"/>
  <arg name="seed" default="1" doc="the recording's: the same calibrated world"/>
  <arg name="rig" default="endoscope"/>
  <arg name="tracker" default="internal"/>
  <arg name="image_width" default="0" doc="the recording's image size"/>
  <arg name="image_height" default="0"/>
  <arg name="rate" default="1.0" doc="rosbag play's speed factor"/>

  <include file="$(find sarpd)/launch/sim_robot.launch">
    <arg name="sim" value="false"/>
    <arg name="delay" value="$(arg delay)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="rig" value="$(arg rig)"/>
  </include>
  <include file="$(find sarpd)/launch/console_sim.launch">
    <arg name="delay" value="$(arg delay)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="rig" value="$(arg rig)"/>
    <arg name="tracker" value="$(arg tracker)"/>
    <arg name="image_width" value="$(arg image_width)"/>
    <arg name="image_height" value="$(arg image_height)"/>
  </include>
  <!-- The console's own outputs in the bag are left out: this console makes its own. -->
  <node pkg="rosbag" type="play" name="sarpd_play" required="true"
        args="--delay 2 --rate $(arg rate) $(arg bag) --topics
              /PSM1/measured_js /PSM1/jaw/measured_js /PSM1/measured_cp /PSM1/setpoint_cp
              /PSM1/local/measured_cp /PSM1/operating_state
              /PSM2/measured_js /PSM2/jaw/measured_js /PSM2/measured_cp /PSM2/setpoint_cp
              /PSM2/local/measured_cp /PSM2/operating_state
              /$(arg rig)/left/image_raw /$(arg rig)/right/image_raw
              /$(arg rig)/left/camera_info /$(arg rig)/right/camera_info
              /MTMR/measured_cp /MTMR/gripper/measured_js /MTML/measured_cp
              /MTML/gripper/measured_js /console/clutch /console/operator_present"/>
</launch>
