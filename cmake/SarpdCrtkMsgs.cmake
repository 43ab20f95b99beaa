# dVRK's operating state (crtk_msgs/operating_state) is in no Debian package: its header is
# generated from the message definition by ROS's own C++ generator (python3-gencpp), so that its
# serialisation and MD5 sum are ROS's. Used by src/ros and by the fuzz preset's ros_inputs target
# (which builds without src/ros).
#   sarpd_crtk_msgs(TARGET OUT_DIR): a custom target generating OUT_DIR/crtk_msgs/<msg>.h
function(sarpd_crtk_msgs target out_dir)
  find_package(PkgConfig REQUIRED)
  find_program(SARPD_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
  find_file(SARPD_GENCPP gen_cpp.py PATHS /usr/lib/gencpp NO_DEFAULT_PATH REQUIRED)
  pkg_get_variable(std_msgs_prefix std_msgs prefix)
  set(msg_dir "${PROJECT_SOURCE_DIR}/src/ros/msg/crtk_msgs")
  set(headers "")
  foreach(msg IN ITEMS operating_state)
    set(header "${out_dir}/crtk_msgs/${msg}.h")
    add_custom_command(
      OUTPUT "${header}"
      COMMAND "${SARPD_SYSTEM_PYTHON}" "${SARPD_GENCPP}" "${msg_dir}/${msg}.msg" -p crtk_msgs
              "-Icrtk_msgs:${msg_dir}" "-Istd_msgs:${std_msgs_prefix}/share/std_msgs/msg"
              -o "${out_dir}/crtk_msgs" -e /usr/share/gencpp
      DEPENDS "${msg_dir}/${msg}.msg" VERBATIM
      COMMENT "gencpp: crtk_msgs/${msg}")
    list(APPEND headers "${header}")
  endforeach()
  add_custom_target(${target} DEPENDS ${headers})
endfunction()
