# Placeholder until the kinematics module lands: an empty interface library so the tree configures.
add_library(sarpd_kinematics INTERFACE)
add_library(sarpd::kinematics ALIAS sarpd_kinematics)
target_link_libraries(sarpd_kinematics INTERFACE sarpd::geometry)
