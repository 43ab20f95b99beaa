// The hand-eye capture format (capture_set.hpp, docs/calibration.md).

#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include <sarpd/calibration/capture_set.hpp>
#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/common/inside_folder.hpp>
#include <sarpd/common/json_fields.hpp>

namespace sarpd::calibration {

namespace fs = std::filesystem;
using namespace json_fields;

namespace {

constexpr const char* kIndexFile = "captures.json";
constexpr const char* kJointsFile = "joints.csv";
constexpr const char* kTruthFile = "ground_truth.json";
constexpr const char* kFormat = "sarpd-handeye-captures";
constexpr int kVersion = 1;

json readJsonFile(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw Error::inFile(path.string(), "", "cannot be opened");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    // Not only parse_error: a number too large for a double is out_of_range.406
    // (fuzz/capture_index).
    throw Error::inFile(path.string(), "", fmt::format("not valid JSON ({})", e.what()));
  }
}

void writeJsonFile(const fs::path& path, const json& j) {
  std::ofstream out(path);
  out << j.dump(2) << '\n';
  if (!out) throw Error::inFile(path.string(), "", "cannot be written");
}

/// A relative path inside the set's folder (no absolute path, no "..").
fs::path insidePath(const fs::path& dir, const json& j, const Place& at) {
  return relativePathInside(dir, string(j, at), at.file, at.field);
}

std::vector<double> csvNumbers(const std::string& line) {
  std::vector<double> values;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(cell, &used);
    } catch (const std::exception&) {
      return {};
    }
    if (cell.find_first_not_of(" \t\r", used) != std::string::npos || !std::isfinite(v)) return {};
    values.push_back(v);
  }
  return values;
}

json cornersJson(const std::vector<geometry::Vec2>& corners) {
  json out = json::array();
  for (const geometry::Vec2& c : corners)
    out.push_back({c.x(), c.y()});
  return out;
}

}  // namespace

CaptureSet readCaptureSet(const fs::path& dir) {
  const fs::path index_path = dir / kIndexFile;
  if (!fs::is_directory(dir))
    throw Error(fmt::format("{}: not a capture folder (it does not exist)", dir.string()));
  const std::string file = index_path.string();
  const json index = readJsonFile(index_path);
  const Place at{file, ""};
  if (string(member(index, "format", at), at / "format") != kFormat)
    fail(at / "format", fmt::format("expected \"{}\"", kFormat));
  if (unsignedInteger(member(index, "version", at), at / "version") != kVersion)
    fail(at / "version", fmt::format("this sarpd reads version {}", kVersion));

  CaptureSet set;
  set.dir = dir;
  set.rig_file = insidePath(dir, member(index, "rig", at), at / "rig");
  const json& arm = member(index, "arm", at);
  set.arm_name = string(member(arm, "name", at / "arm"), at / "arm" / "name");
  set.arm_model = string(member(arm, "arm_model", at / "arm"), at / "arm" / "arm_model");
  set.tool_model = string(member(arm, "tool_model", at / "arm"), at / "arm" / "tool_model");

  const Place board_at = at / "board";
  const json& board = member(index, "board", at);
  set.mount.board.cols =
      static_cast<int>(unsignedInteger(member(board, "cols", board_at), board_at / "cols"));
  set.mount.board.rows =
      static_cast<int>(unsignedInteger(member(board, "rows", board_at), board_at / "rows"));
  set.mount.board.square_m =
      finiteNumber(member(board, "square_m", board_at), board_at / "square_m");
  try {
    set.mount.board.validate();
  } catch (const Error& e) {
    fail(board_at, e.what());
  }
  const std::string link = string(member(board, "link", board_at), board_at / "link");
  const std::optional<kinematics::PsmLink> parsed = kinematics::psmLinkFromName(link);
  if (!parsed) fail(board_at / "link", fmt::format("unknown link '{}'", link));
  set.mount.link = *parsed;
  set.mount.T_link_board = pose(member(board, "T_link_board", board_at), board_at / "T_link_board");

  const json& images = anyArray(member(index, "images", at), at / "images");
  for (std::size_t i = 0; i < images.size(); ++i) {
    const Place image_at = at / "images";
    CaptureImages c;
    c.left = insidePath(dir, member(images[i], "left", image_at[i]), image_at[i] / "left");
    if (images[i].contains("right"))
      c.right = insidePath(dir, images[i]["right"], image_at[i] / "right");
    set.images.push_back(std::move(c));
  }

  const fs::path joints_name = insidePath(dir, member(index, "joints", at), at / "joints");
  const fs::path joints_path = dir / joints_name;
  std::ifstream in(joints_path);
  if (!in) throw Error::inFile(joints_path.string(), "", "cannot be opened");
  std::string line;
  std::size_t line_no = 0;
  bool header = true;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (header) {  // q1,q2,q3,q4,q5,q6,jaw
      header = false;
      if (line.find("q1") != std::string::npos) continue;
    }
    const std::vector<double> v = csvNumbers(line);
    if (v.size() != 7)
      throw Error::inFile(joints_path.string(), fmt::format("line {}", line_no),
                          "expected 7 finite numbers: q1,q2,q3,q4,q5,q6,jaw");
    set.joints.push_back({v[0], v[1], v[2], v[3], v[4], v[5]});
    set.jaws.push_back(v[6]);
  }
  if (set.joints.size() != set.images.size())
    throw Error::inFile(joints_path.string(), "",
                        fmt::format("{} rows of joints for the {} images {} lists",
                                    set.joints.size(), set.images.size(), kIndexFile));
  return set;
}

void writeCaptureSet(const CaptureSet& set) {
  if (set.joints.size() != set.images.size() || set.jaws.size() != set.images.size())
    throw Error(fmt::format("writeCaptureSet: {} images, {} joint rows, {} jaws", set.images.size(),
                            set.joints.size(), set.jaws.size()));
  json images = json::array();
  for (const CaptureImages& c : set.images) {
    json entry = {{"left", c.left.generic_string()}};
    if (!c.right.empty()) entry["right"] = c.right.generic_string();
    images.push_back(entry);
  }
  const json index = {
      {"format", kFormat},
      {"version", kVersion},
      {"rig", set.rig_file.generic_string()},
      {"arm",
       {{"name", set.arm_name}, {"arm_model", set.arm_model}, {"tool_model", set.tool_model}}},
      {"board",
       {{"cols", set.mount.board.cols},
        {"rows", set.mount.board.rows},
        {"square_m", set.mount.board.square_m},
        {"link", std::string(kinematics::psmLinkName(set.mount.link))},
        {"T_link_board", fromPose(set.mount.T_link_board)}}},
      {"joints", kJointsFile},
      {"images", images}};
  writeJsonFile(set.dir / kIndexFile, index);

  std::ofstream out(set.dir / kJointsFile);
  out << "q1,q2,q3,q4,q5,q6,jaw\n";
  for (std::size_t i = 0; i < set.joints.size(); ++i) {
    for (const double q : set.joints[i])
      out << fmt::format("{},", q);
    out << fmt::format("{}\n", set.jaws[i]);
  }
  if (!out) throw Error::inFile((set.dir / kJointsFile).string(), "", "cannot be written");
}

camera::StereoRig readCaptureRig(const CaptureSet& set) {
  return camera::readOpenCvStereoCalibration(set.dir / set.rig_file, 1e-3);
}

std::optional<CaptureTruth> readCaptureTruth(const fs::path& dir) {
  const fs::path path = dir / kTruthFile;
  if (!fs::exists(path)) return std::nullopt;
  const std::string file = path.string();
  const json j = readJsonFile(path);
  const Place at{file, ""};
  CaptureTruth t;
  t.T_cam_base = pose(member(j, "T_cam_base", at), at / "T_cam_base");
  t.T_link_board = pose(member(j, "T_link_board", at), at / "T_link_board");
  t.square_m = finiteNumber(member(j, "square_m", at), at / "square_m");
  t.corner_noise_px = finiteNumber(member(j, "corner_noise_px", at), at / "corner_noise_px");
  const json& corners = anyArray(member(j, "corners_left_px", at), at / "corners_left_px");
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Place image_at = (at / "corners_left_px")[i];
    std::vector<geometry::Vec2> image;
    const json& list = anyArray(corners[i], image_at);
    for (std::size_t k = 0; k < list.size(); ++k) {
      (void)array(list[k], image_at[k], 2);
      image.emplace_back(finiteNumber(list[k][0], image_at[k][0]),
                         finiteNumber(list[k][1], image_at[k][1]));
    }
    t.corners_left_px.push_back(std::move(image));
  }
  return t;
}

void writeCaptureTruth(const fs::path& dir, const CaptureTruth& truth) {
  json corners = json::array();
  for (const auto& image : truth.corners_left_px)
    corners.push_back(cornersJson(image));
  writeJsonFile(dir / kTruthFile, {{"T_cam_base", fromPose(truth.T_cam_base)},
                                   {"T_link_board", fromPose(truth.T_link_board)},
                                   {"square_m", truth.square_m},
                                   {"corner_noise_px", truth.corner_noise_px},
                                   {"corners_left_px", corners}});
}

}  // namespace sarpd::calibration
