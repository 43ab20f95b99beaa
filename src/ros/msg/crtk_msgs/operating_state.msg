# CRTK's operating state of a robot (collaborative-robotics/crtk_msgs), as dVRK 2.x publishes it
# on /<arm>/operating_state: state is DISABLED, ENABLED, PAUSED or FAULT. The same fields as
# crtk_msgs' own, so the same MD5 sum on the wire (comments do not count).
std_msgs/Header header
string state
bool is_homed
bool is_busy
