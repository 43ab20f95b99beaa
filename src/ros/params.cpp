#include <cmath>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include <sarpd/ros/params.hpp>

namespace sarpd::ros1 {

std::uint64_t unsignedParam(const ::ros::NodeHandle& nh, const std::string& name,
                            std::uint64_t fallback) {
  const int value = param<int>(nh, name, static_cast<int>(fallback));
  if (value < 0)
    throw Error(
        fmt::format("parameter {}/{}: must be >= 0, got {}", nh.getNamespace(), name, value));
  return static_cast<std::uint64_t>(value);
}

std::vector<std::string> stringList(const ::ros::NodeHandle& nh, const std::string& name,
                                    const std::vector<std::string>& fallback) {
  if (!nh.hasParam(name)) return fallback;
  std::string one;
  if (nh.getParam(name, one)) {
    // `_name:=[a, b]` on a command line reaches roscpp as one string: read it as the list.
    if (one.size() >= 2 && one.front() == '[' && one.back() == ']') {
      std::vector<std::string> list;
      std::string item;
      for (const char c : one.substr(1, one.size() - 2) + ",") {
        if (c != ',') {
          item += c;
          continue;
        }
        const auto first = item.find_first_not_of(" \t");
        const auto last = item.find_last_not_of(" \t");
        if (first != std::string::npos) list.push_back(item.substr(first, last - first + 1));
        item.clear();
      }
      return list;
    }
    return {one};
  }
  std::vector<std::string> list;
  if (!nh.getParam(name, list))
    throw Error(
        fmt::format("parameter {}/{}: expected a list of strings", nh.getNamespace(), name));
  return list;
}

std::optional<geometry::Pose> poseParam(const ::ros::NodeHandle& nh, const std::string& name) {
  if (!nh.hasParam(name)) return std::nullopt;
  const std::string where = fmt::format("parameter {}/{}", nh.getNamespace(), name);
  std::vector<double> v;
  if (!nh.getParam(name, v)) {
    // A list of numbers from a command line arrives as one string.
    std::vector<std::string> items = stringList(nh, name, {});
    v.clear();
    for (const std::string& item : items) {
      std::size_t used = 0;
      double x = 0.0;
      try {
        x = std::stod(item, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != item.size())
        throw Error(
            fmt::format("{}: '{}' is not a number ([x, y, z, qx, qy, qz, qw])", where, item));
      v.push_back(x);
    }
  }
  if (v.size() != 7)
    throw Error(fmt::format("{}: {} numbers, expected [x, y, z, qx, qy, qz, qw]", where, v.size()));
  for (const double x : v)
    if (!std::isfinite(x)) throw Error(fmt::format("{}: a number is not finite", where));
  Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  if (std::abs(q.norm() - 1.0) > 1e-3)
    throw Error(fmt::format("{}: the quaternion's norm is {}, expected 1", where, q.norm()));
  q.normalize();
  geometry::Pose T = geometry::Pose::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = geometry::Vec3(v[0], v[1], v[2]);
  return T;
}

std::vector<std::string> defaultMasters(const std::vector<std::string>& arms) {
  std::vector<std::string> masters;
  for (const std::string& arm : arms) {
    if (arm == "PSM1")
      masters.emplace_back("MTMR");
    else if (arm == "PSM2")
      masters.emplace_back("MTML");
    else
      throw Error(fmt::format("arm {} has no default master: set ~masters, one per arm", arm));
  }
  return masters;
}

std::vector<std::string> masterNames(const ::ros::NodeHandle& nh,
                                     const std::vector<std::string>& arms) {
  if (!nh.hasParam("masters")) return defaultMasters(arms);
  std::vector<std::string> masters = stringList(nh, "masters", {});
  if (masters.size() != arms.size())
    throw Error(fmt::format("parameter {}/masters: {} names for {} arms", nh.getNamespace(),
                            masters.size(), arms.size()));
  return masters;
}

std::string joinTopic(const std::string& ns, const std::string& name) {
  std::string n = name;
  while (!n.empty() && n.front() == '/')
    n.erase(n.begin());
  if (ns.empty()) return n;
  std::string s = ns;
  while (!s.empty() && s.back() == '/')
    s.pop_back();
  return s + "/" + n;
}

}  // namespace sarpd::ros1
