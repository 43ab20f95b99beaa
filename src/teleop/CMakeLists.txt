# teleop: clocks, delay channel (eq. 3), master->slave mapping (eq. 1-2), the servo step shared by
# the simulated slave and the predictor, opacity (eq. 7-8).
sarpd_add_module(teleop
  SOURCES clock.cpp delay_channel_options.cpp teleop_mapping.cpp opacity.cpp slave_servo.cpp
          predictor.cpp simulated_psm.cpp joint_response.cpp slave_response.cpp
  PUBLIC_DEPS Eigen3::Eigen sarpd::kinematics sarpd::geometry sarpd::common
  PRIVATE_DEPS fmt::fmt)

if(SARPD_BUILD_TESTS)
  sarpd_add_test(teleop_delay_test SOURCES clock_test.cpp delay_channel_test.cpp DEPS sarpd::teleop)
  sarpd_add_test(teleop_test
    SOURCES teleop_mapping_test.cpp opacity_test.cpp slave_servo_test.cpp predictor_test.cpp
            simulated_psm_test.cpp teleop_loop_test.cpp joint_response_test.cpp
            slave_response_test.cpp
    DEPS sarpd::teleop sarpd::kinematics)
endif()
