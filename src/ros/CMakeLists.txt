# ros: the ROS 1 adapter (docs/architecture.md, docs/ros.md). Debian's ROS packages through pkg-config and
# plain CMake, no catkin: the nodes are put, with the launch files and a package.xml, into
# ${PROJECT_BINARY_DIR}/ros/sarpd, a ROS package that roslaunch finds through ROS_PACKAGE_PATH.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SARPD_ROS1 IMPORTED_TARGET roscpp rosconsole roscpp_serialization rostime
                  std_msgs sensor_msgs geometry_msgs topic_tools)
# rosbag's C++ API: sarpd_bag_to_dataset reads a bag in order, without playing it. Debian's
# rosbag_storage.pc requires a pluginlib.pc that no package ships: the libraries directly.
find_library(SARPD_ROSBAG_STORAGE rosbag_storage REQUIRED)
find_library(SARPD_ROSLZ4 roslz4 REQUIRED)
find_library(SARPD_CLASS_LOADER class_loader REQUIRED)
find_library(SARPD_CONSOLE_BRIDGE console_bridge REQUIRED)
find_package(Boost REQUIRED COMPONENTS filesystem)
# rosbag's header includes pluginlib's, which includes Debian's class_loader 2 and rcpputils
# (librcpputils-dev, librcutils-dev) and ament_index_cpp (libament-index-cpp-dev); Debian installs
# each one folder down.
set(SARPD_ROSBAG_INCLUDES "")
foreach(header IN ITEMS pluginlib/class_loader.hpp class_loader/multi_library_class_loader.hpp
                        rcpputils/shared_library.hpp rcutils/allocator.h
                        ament_index_cpp/get_package_prefix.hpp)
  string(REGEX REPLACE "/.*" "" package "${header}")
  string(MAKE_C_IDENTIFIER "${package}" id)
  find_path(SARPD_${id}_INCLUDE "${header}" PATH_SUFFIXES "${package}" REQUIRED)
  list(APPEND SARPD_ROSBAG_INCLUDES "${SARPD_${id}_INCLUDE}")
endforeach()
if(NOT SARPD_ROS1_FOUND)
  message(FATAL_ERROR "SARPD_WITH_ROS is ON but Debian's ROS 1 packages were not found by "
                      "pkg-config: run scripts/install-deps.sh, or configure with "
                      "-DSARPD_WITH_ROS=OFF to build without the ROS nodes")
endif()

# dVRK's operating state (crtk_msgs/operating_state), generated (cmake/SarpdCrtkMsgs.cmake).
include("${PROJECT_SOURCE_DIR}/cmake/SarpdCrtkMsgs.cmake")
set(SARPD_ROS_MSG_DIR "${CMAKE_CURRENT_BINARY_DIR}/generated")
sarpd_crtk_msgs(sarpd_crtk_msgs "${SARPD_ROS_MSG_DIR}")

# The adapter's library: conversions and the relay use ROS; the frame assembler, the link
# monitor and the base frame estimate are ROS-free (tested without a master).
sarpd_add_module(ros
  SOURCES frame_assembler.cpp link_monitor.cpp conversions.cpp delay_relay.cpp base_frame.cpp
          params.cpp console_world.cpp robot_side_inputs.cpp master_inputs.cpp
          arm_state_inputs.cpp session_recording.cpp
  PUBLIC_DEPS sarpd::console sarpd::sim_pipeline sarpd::sim sarpd::tracking sarpd::render
              sarpd::teleop sarpd::camera sarpd::calibration PkgConfig::SARPD_ROS1 ${OpenCV_LIBS}
  PRIVATE_DEPS fmt::fmt)
add_dependencies(sarpd_ros sarpd_crtk_msgs)
target_include_directories(sarpd_ros SYSTEM PUBLIC "${SARPD_ROS_MSG_DIR}")
# GCC 12 reports a false -Wrestrict in std::string at -O3 (GCC bug 105329) in roscpp's headers.
target_compile_options(sarpd_ros PUBLIC $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

set(SARPD_ROS_PACKAGE_DIR "${PROJECT_BINARY_DIR}/ros/sarpd")
# Targets ros_<node> (sarpd_sim is the simulator's library), programs sarpd_<node>.
foreach(node console delay sim tracker record_dataset bag_to_dataset capture)
  add_executable(ros_${node} ${node}_node.cpp)
  target_link_libraries(ros_${node} PRIVATE sarpd::ros fmt::fmt)
  set_target_properties(ros_${node} PROPERTIES OUTPUT_NAME sarpd_${node}
                                               RUNTIME_OUTPUT_DIRECTORY "${SARPD_ROS_PACKAGE_DIR}/bin")
  sarpd_set_warnings(ros_${node})
  sarpd_tsan_serial_opencv(ros_${node})
  sarpd_use_program_allocator(ros_${node})
endforeach()
target_link_libraries(ros_bag_to_dataset PRIVATE ${SARPD_ROSBAG_STORAGE} ${SARPD_ROSLZ4}
                      ${SARPD_CLASS_LOADER} ${SARPD_CONSOLE_BRIDGE} Boost::filesystem)
target_include_directories(ros_bag_to_dataset SYSTEM PRIVATE ${SARPD_ROSBAG_INCLUDES})

# The ROS package around them: package.xml and the launch files (copied at configure time).
configure_file(package.xml.in "${SARPD_ROS_PACKAGE_DIR}/package.xml" @ONLY)
file(GLOB SARPD_LAUNCH_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/launch/*.launch")
foreach(launch IN LISTS SARPD_LAUNCH_FILES)
  get_filename_component(name "${launch}" NAME)
  configure_file("${launch}" "${SARPD_ROS_PACKAGE_DIR}/launch/${name}" COPYONLY)
endforeach()

# Installed as the build tree has it: with ROS_PACKAGE_PATH=PREFIX/share/sarpd/ros, roslaunch
# finds sarpd's nodes and launch files (cmake/Install.cmake); the nodes when they were built.
set(SARPD_ROS_INSTALL_DIR "${CMAKE_INSTALL_DATADIR}/sarpd/ros/sarpd")
foreach(node console delay sim tracker record_dataset bag_to_dataset capture)
  install(TARGETS ros_${node} RUNTIME DESTINATION "${SARPD_ROS_INSTALL_DIR}/bin" COMPONENT sarpd
          OPTIONAL)
endforeach()
install(FILES "${SARPD_ROS_PACKAGE_DIR}/package.xml" DESTINATION "${SARPD_ROS_INSTALL_DIR}"
        COMPONENT sarpd)
install(FILES ${SARPD_LAUNCH_FILES} DESTINATION "${SARPD_ROS_INSTALL_DIR}/launch" COMPONENT sarpd)

if(SARPD_BUILD_TESTS)
  sarpd_add_test(ros_test
    SOURCES frame_assembler_test.cpp link_monitor_test.cpp conversions_test.cpp params_test.cpp
            base_frame_test.cpp
    DEPS sarpd::ros)
  # The nodes on a roscore of their own (a free port), as a lab runs them: tests/ros/.
  file(GLOB SARPD_ROS_TESTS CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/tests/ros/test_*.py")
  foreach(script IN LISTS SARPD_ROS_TESTS)
    get_filename_component(test_name "${script}" NAME_WE)
    add_test(NAME ros.${test_name}
             COMMAND "${SARPD_SYSTEM_PYTHON}" "${script}" "${PROJECT_BINARY_DIR}/ros")
    # Each starts a stack that wants both cores: one at a time.
    # 77: skipped, with the reason printed (the two-host test without root).
    set_tests_properties(ros.${test_name} PROPERTIES LABELS integration RUN_SERIAL TRUE
                                                     TIMEOUT 300 SKIP_RETURN_CODE 77)
  endforeach()
endif()
