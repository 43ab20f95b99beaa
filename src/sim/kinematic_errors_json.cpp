#include <sarpd/sim/kinematic_errors_json.hpp>

namespace sarpd::sim {

using nlohmann::json;
using namespace json_fields;

json kinematicErrorsJson(const KinematicErrors& e) {
  json j;
  j["joint_offset"] = fromJoints(e.joint_offset);
  j["insertion_offset_m"] = e.insertion_offset;
  j["shaft_length_m"] = e.shaft_length;
  j["wrist_length_m"] = e.wrist_length;
  j["tip_length_m"] = e.tip_length;
  j["insertion_scale"] = e.insertion_scale;
  j["wrist_coupling"] = json::array();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      j["wrist_coupling"].push_back(e.wrist_coupling(r, c));
  j["wrist_backlash_rad"] = e.wrist_backlash;
  return j;
}

KinematicErrors readKinematicErrors(const json& j, const Place& at) {
  KinematicErrors e;
  e.joint_offset = joints(member(j, "joint_offset", at), at / "joint_offset");
  const auto number = [&](const char* key) { return finiteNumber(member(j, key, at), at / key); };
  e.insertion_offset = number("insertion_offset_m");
  e.shaft_length = number("shaft_length_m");
  e.wrist_length = number("wrist_length_m");
  e.tip_length = number("tip_length_m");
  e.insertion_scale = number("insertion_scale");
  const json& coupling = array(member(j, "wrist_coupling", at), at / "wrist_coupling", 9);
  for (std::size_t k = 0; k < 9; ++k)
    e.wrist_coupling(static_cast<Eigen::Index>(k / 3), static_cast<Eigen::Index>(k % 3)) =
        finiteNumber(coupling[k], (at / "wrist_coupling")[k]);
  const json& backlash = array(member(j, "wrist_backlash_rad", at), at / "wrist_backlash_rad", 3);
  for (std::size_t k = 0; k < 3; ++k) {
    e.wrist_backlash[k] = finiteNumber(backlash[k], (at / "wrist_backlash_rad")[k]);
    if (e.wrist_backlash[k] < 0.0) fail((at / "wrist_backlash_rad")[k], "must be >= 0");
  }
  return e;
}

}  // namespace sarpd::sim
