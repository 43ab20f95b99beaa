# Placeholder until the camera module lands: an empty interface library so the tree configures.
add_library(sarpd_camera INTERFACE)
add_library(sarpd::camera ALIAS sarpd_camera)
target_link_libraries(sarpd_camera INTERFACE sarpd::geometry)
