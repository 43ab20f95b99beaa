<!-- Hand-eye captures on a real dVRK (docs/real-dvrk.md, docs/calibration.md): with the
     checkerboard on the tool, each press of the camera pedal (or Enter in this terminal, with
     `rosrun sarpd sarpd_capture ...` instead) saves the newest stereo pair and the arm's joints.
       roslaunch sarpd capture.launch out:=/path/PSM1-captures arm:=PSM1 board:=8x5 square:=0.004 \
                 left_camera_info:=/path/left.yaml right_camera_info:=/path/right.yaml
     then: sarpd calibrate handeye /path/PSM1-captures --out PSM1.yaml -->
<launch>
  <arg name="out" doc="the capture set's folder (must not exist, or be empty)"/>
  <arg name="arm" default="PSM1"/>
  <arg name="arm_model" default="PSM-Classic"/>
  <arg name="tool_model" default="LND400006"/>
  <arg name="board" doc="the board's inner corners, COLSxROWS"/>
  <arg name="square" doc="the board's square size (m)"/>
  <arg name="board_link" default="roll" doc="the link the board is mounted on"/>
  <arg name="rig" default="jhu_daVinci" doc="the video topics are /RIG/left/image_raw ..."/>
  <arg name="left_camera_info" doc="camera_calibration's left.yaml"/>
  <arg name="right_camera_info" doc="camera_calibration's right.yaml"/>
  <arg name="pedal" default="console/camera" doc="the pedal that takes a capture"/>

  <node pkg="sarpd" type="sarpd_capture" name="sarpd_capture" output="screen" required="true">
    <param name="out" value="$(arg out)"/>
    <param name="arm" value="$(arg arm)"/>
    <param name="arm_model" value="$(arg arm_model)"/>
    <param name="tool_model" value="$(arg tool_model)"/>
    <param name="board" value="$(arg board)"/>
    <param name="square_m" value="$(arg square)"/>
    <param name="board_link" value="$(arg board_link)"/>
    <param name="rig" value="$(arg rig)"/>
    <param name="left_camera_info" value="$(arg left_camera_info)"/>
    <param name="right_camera_info" value="$(arg right_camera_info)"/>
    <param name="pedal" value="$(arg pedal)"/>
  </node>
</launch>
