#include <cmath>
#include <limits>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/common/json_fields.hpp>

namespace sarpd::json_fields {

void fail(const Place& at, const std::string& problem) {
  throw Error::inFile(at.file, at.field, problem);
}

json fromPose(const geometry::Pose& T) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) {
    json row = json::array();
    for (int c = 0; c < 4; ++c)
      row.push_back(T.matrix()(r, c));
    rows.push_back(row);
  }
  return rows;
}

json fromJoints(const Joints6& q) {
  json out = json::array();
  for (const double v : q)
    out.push_back(v);
  return out;
}

Place Place::operator/(const std::string& child) const {
  return {file, field.empty() ? child : field + "." + child};
}

Place Place::operator[](std::size_t i) const {
  return {file, fmt::format("{}[{}]", field, i)};
}

const json& member(const json& object, const char* key, const Place& at) {
  if (!object.is_object()) fail(at, "expected an object");
  const auto it = object.find(key);
  if (it == object.end()) fail(at / key, "missing");
  return *it;
}

double finiteNumber(const json& j, const Place& at) {
  if (!j.is_number()) fail(at, fmt::format("expected a number, got {}", j.dump()));
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(at, "not a finite number");
  return v;
}

std::uint64_t unsignedInteger(const json& j, const Place& at) {
  if (!j.is_number_unsigned() && !(j.is_number_integer() && j.get<std::int64_t>() >= 0))
    fail(at, fmt::format("expected an integer >= 0, got {}", j.dump()));
  return j.get<std::uint64_t>();
}

StampNs stamp(const json& j, const Place& at) {
  if (!j.is_number_integer())
    fail(at, fmt::format("expected integer nanoseconds, got {}", j.dump()));
  const StampNs t = j.get<StampNs>();
  if (t < 0) fail(at, fmt::format("a stamp must be >= 0, got {}", t));
  return t;
}

bool boolean(const json& j, const Place& at) {
  if (!j.is_boolean()) fail(at, fmt::format("expected true or false, got {}", j.dump()));
  return j.get<bool>();
}

std::string string(const json& j, const Place& at) {
  if (!j.is_string()) fail(at, fmt::format("expected a string, got {}", j.dump()));
  return j.get<std::string>();
}

const json& anyArray(const json& j, const Place& at) {
  if (!j.is_array()) fail(at, "expected an array");
  return j;
}

const json& array(const json& j, const Place& at, std::size_t expected_size) {
  (void)anyArray(j, at);
  if (j.size() != expected_size)
    fail(at, fmt::format("expected {} entries, got {}", expected_size, j.size()));
  return j;
}

geometry::Pose pose(const json& j, const Place& at) {
  (void)array(j, at, 4);
  geometry::Pose T = geometry::Pose::Identity();
  for (std::size_t r = 0; r < 4; ++r) {
    (void)array(j[r], at[r], 4);
    for (std::size_t c = 0; c < 4; ++c)
      T.matrix()(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
          finiteNumber(j[r][c], at[r][c]);
  }
  const Eigen::Matrix4d& M = T.matrix();
  if (M(3, 0) != 0.0 || M(3, 1) != 0.0 || M(3, 2) != 0.0 || M(3, 3) != 1.0)
    fail(at, "the last row of a pose must be 0 0 0 1");
  const geometry::Mat3 R = T.linear();
  if ((R.transpose() * R - geometry::Mat3::Identity()).norm() > 1e-6 || R.determinant() < 0.0)
    fail(at, "not a rotation (R^T R != I or det R < 0)");
  return T;
}

Joints6 joints(const json& j, const Place& at) {
  Joints6 q{};
  (void)array(j, at, q.size());
  for (std::size_t i = 0; i < q.size(); ++i)
    q[i] = finiteNumber(j[i], at[i]);
  return q;
}

geometry::Vec3 vec3(const json& j, const Place& at) {
  (void)array(j, at, 3);
  return {finiteNumber(j[0], at[0]), finiteNumber(j[1], at[1]), finiteNumber(j[2], at[2])};
}

}  // namespace sarpd::json_fields
