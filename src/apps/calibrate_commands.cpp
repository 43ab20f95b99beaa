// `sarpd calibrate handeye` and `sarpd calibrate stereo`: an arm's hand-eye and the endoscope's
// stereo calibration from a checkerboard capture set (issue 7, docs/calibration.md).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <sarpd/calibration/capture_set.hpp>
#include <sarpd/calibration/hand_eye_calibration.hpp>
#include <sarpd/calibration/hand_eye_file.hpp>
#include <sarpd/calibration/opencv_hand_eye.hpp>
#include <sarpd/calibration/stereo_calibration.hpp>
#include <sarpd/camera/camera_info_yaml.hpp>
#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/common/json_fields.hpp>
#include <sarpd/geometry/so3.hpp>
#include <sarpd/kinematics/builtin.hpp>

#include "commands.hpp"
#include "pipeline_outputs.hpp"

namespace sarpd::apps {

namespace {

namespace fs = std::filesystem;

struct HandEyeArgs {
  std::string dataset;
  std::string out;
  std::string board;  ///< empty: the set's
  double square_m = 0.0;
  std::string report;
  bool left_only = false;
};

struct PoseError {
  double mm = 0.0;
  double deg = 0.0;
};
PoseError poseError(const geometry::Pose& a, const geometry::Pose& b) {
  return {1e3 * (a.translation() - b.translation()).norm(),
          geometry::so3Minus(a.linear(), b.linear()).norm() * 180.0 / M_PI};
}

/// The set's board with --board / --square applied.
calibration::CheckerboardSpec boardOf(const calibration::CaptureSet& set, const std::string& board,
                                      double square_m) {
  calibration::CheckerboardSpec spec = set.mount.board;
  if (!board.empty()) {
    const auto [cols, rows] = calibration::parseBoardSize(board, "--board");
    spec.cols = cols;
    spec.rows = rows;
  }
  if (square_m != 0.0) spec.square_m = square_m;
  try {
    spec.validate();
  } catch (const Error& e) {
    throw Error(fmt::format("--board/--square: {}", e.what()));
  }
  return spec;
}

/// The board's corners in one image of the set (nullopt: not found). The image must be
/// `expected` in size (set it from the first image when it is empty); sarpd::Error naming the
/// file otherwise, or when it cannot be read.
std::optional<std::vector<geometry::Vec2>> cornersIn(const calibration::CaptureSet& set,
                                                     const fs::path& name,
                                                     const calibration::CheckerboardSpec& board,
                                                     cv::Size& expected, const char* what) {
  const fs::path path = set.dir / name;
  const cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
  if (image.empty()) throw Error(fmt::format("{}: cannot be read as an image", path.string()));
  if (expected.empty()) expected = image.size();
  if (image.size() != expected)
    throw Error(fmt::format("{}: {}x{}, {} is {}x{}", path.string(), image.cols, image.rows, what,
                            expected.width, expected.height));
  return calibration::detectCheckerboard(image, board);
}

void runHandEye(const HandEyeArgs& args) {
  calibration::CaptureSet set = calibration::readCaptureSet(args.dataset);
  set.mount.board = boardOf(set, args.board, args.square_m);
  const camera::StereoRig rig = calibration::readCaptureRig(set);
  const kinematics::Psm psm(kinematics::builtinArm(set.arm_model),
                            kinematics::builtinTool(set.tool_model));
  const std::optional<calibration::CaptureTruth> truth =
      calibration::readCaptureTruth(args.dataset);

  Progress progress("sarpd calibrate handeye: corners");
  cv::Size left_size(rig.left.width, rig.left.height);
  cv::Size right_size(rig.right.width, rig.right.height);
  std::vector<calibration::CaptureObservation> observations;
  bool stereo = !args.left_only;
  for (std::size_t j = 0; j < set.images.size(); ++j) {
    const bool right = stereo && !set.images[j].right.empty();
    observations.push_back(
        {cornersIn(set, set.images[j].left, set.mount.board, left_size, "the rig's left camera"),
         psm.fk(set.joints[j], set.jaws[j]).link(set.mount.link),
         right ? cornersIn(set, set.images[j].right, set.mount.board, right_size,
                           "the rig's right camera")
               : std::nullopt});
    progress.update(static_cast<double>(j + 1) / static_cast<double>(set.images.size()));
  }
  stereo = stereo && std::any_of(observations.begin(), observations.end(),
                                 [](const auto& o) { return o.right_corners_px.has_value(); });

  // The paper's (left images) always, for the comparison with OpenCV's methods on the same
  // images; both cameras' when the set has right images, and that is the result written.
  const calibration::HandEyeCalibrationResult left =
      calibration::calibrateHandEye(rig.left, set.mount, observations);
  const calibration::HandEyeCalibrationResult r =
      stereo ? calibration::calibrateHandEye(rig, set.mount, observations) : left;
  const std::vector<calibration::OpenCvHandEyeRow> cv_rows =
      calibration::openCvHandEye(rig.left, set.mount, observations, left);

  // Per image, then the comparison.
  std::printf("image  used  reading   right  RMS px  reason\n");
  for (std::size_t j = 0; j < r.images.size(); ++j) {
    const calibration::ImageReport& im = r.images[j];
    std::printf("%5zu  %-4s  %-8s  %-5s  %6.3f  %s\n", j, im.used ? "yes" : "no",
                im.T_cam_board ? (im.reversed ? "reversed" : "as found") : "-",
                im.right_used ? "yes" : "no", im.rms_px, im.reason.c_str());
  }
  std::printf(
      "\n%zu of %zu images used; RMS %.3f px (%.3f px at the average of the per-image "
      "estimates); square %.5f mm; %d solver iterations\n\n",
      r.used, r.images.size(), r.rms_px, r.initial_rms_px, 1e3 * r.square_m, r.iterations);
  std::printf("%-22s %9s %s\n", "method", "RMS px",
              truth ? "  translation error mm  rotation error deg" : "");
  const auto row = [&](const std::string& name, double rms, const geometry::Pose& T) {
    if (truth) {
      const PoseError e = poseError(T, truth->T_cam_base);
      std::printf("%-22s %9.3f %21.3f %19.4f\n", name.c_str(), rms, e.mm, e.deg);
    } else {
      std::printf("%-22s %9.3f\n", name.c_str(), rms);
    }
  };
  if (stereo) row("sarpd, both images", r.rms_px, r.T_cam_base);
  row("sarpd, left images", left.rms_px, left.T_cam_base);
  row("per-image average", r.initial_rms_px, r.T_cam_base_initial);
  for (const auto& c : cv_rows) {
    if (c.ok)
      row("cv::" + c.method, c.rms_px, c.T_cam_base);
    else
      std::printf("cv::%-18s failed: %s\n", c.method.c_str(), c.problem.c_str());
  }
  // A simulated set: how far the detector's corners (in the reading used) lie from the drawn
  // corners' ideal pixels, i.e. the corner noise the solve actually saw.
  std::optional<double> corner_error_px;
  if (truth) {
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t j = 0; j < left.images.size() && j < truth->corners_left_px.size(); ++j) {
      const std::vector<geometry::Vec2>& reading = left.images[j].corners_px;
      const auto& drawn = truth->corners_left_px[j];
      if (reading.empty() || reading.size() != drawn.size()) continue;
      for (std::size_t i = 0; i < reading.size(); ++i)
        sum += (reading[i] - drawn[i]).squaredNorm();
      n += reading.size();
    }
    if (n > 0) corner_error_px = std::sqrt(sum / static_cast<double>(n));
    std::printf("\nsquare size error %.3f %%", 100.0 * (r.square_m / truth->square_m - 1.0));
    if (corner_error_px)
      std::printf("; detected corners %.3f px (RMS) from the drawn ones (%.2f px drawn in)",
                  *corner_error_px, truth->corner_noise_px);
    std::printf("\n");
  }

  const fs::path out(args.out);
  if (out.has_parent_path()) fs::create_directories(out.parent_path());
  calibration::HandEyeFile file;
  file.arm = set.arm_name;
  file.T_cam_base = r.T_cam_base;
  file.board_link = std::string(kinematics::psmLinkName(set.mount.link));
  file.T_link_board = r.T_link_board;
  file.square_m = r.square_m;
  file.rms_px = r.rms_px;
  file.images_used = static_cast<int>(r.used);
  calibration::writeHandEyeYaml(out, file);
  const fs::path stem = out.parent_path() / out.stem();
  const fs::path cv_json = stem.string() + "-registration-open-cv.json";
  const fs::path dvrk_json = stem.string() + "-registration-dVRK.json";
  calibration::writeDvrkRegistrationJson(cv_json, r.T_cam_base, "camera", false);
  calibration::writeDvrkRegistrationJson(dvrk_json, r.T_cam_base, "camera", true);

  nlohmann::json report = {{"arm", set.arm_name},
                           {"both_images", stereo},
                           {"images", r.images.size()},
                           {"used", r.used},
                           {"rms_px", r.rms_px},
                           {"initial_rms_px", r.initial_rms_px},
                           {"square_m", r.square_m},
                           {"T_cam_base", json_fields::fromPose(r.T_cam_base)},
                           {"T_link_board", json_fields::fromPose(r.T_link_board)}};
  nlohmann::json per_image = nlohmann::json::array();
  for (const auto& im : r.images)
    per_image.push_back({{"used", im.used},
                         {"reason", im.reason},
                         {"rms_px", im.rms_px},
                         {"reversed", im.reversed},
                         {"right_used", im.right_used}});
  report["per_image"] = per_image;
  nlohmann::json methods = nlohmann::json::array();
  const auto methodJson = [&](const std::string& name, bool ok, double rms,
                              const geometry::Pose& T) {
    nlohmann::json m = {{"method", name}, {"ok", ok}};
    if (ok) {
      m["rms_px"] = rms;
      m["T_cam_base"] = json_fields::fromPose(T);
      if (truth) {
        const PoseError e = poseError(T, truth->T_cam_base);
        m["translation_error_mm"] = e.mm;
        m["rotation_error_deg"] = e.deg;
      }
    }
    methods.push_back(m);
  };
  methodJson("sarpd", true, r.rms_px, r.T_cam_base);
  methodJson("sarpd_left", true, left.rms_px, left.T_cam_base);
  methodJson("average", true, r.initial_rms_px, r.T_cam_base_initial);
  for (const auto& c : cv_rows)
    methodJson(c.method, c.ok, c.rms_px, c.T_cam_base);
  report["methods"] = methods;
  if (truth) report["square_error"] = r.square_m / truth->square_m - 1.0;
  if (corner_error_px) report["corner_error_px"] = *corner_error_px;
  const fs::path report_path =
      args.report.empty() ? fs::path(stem.string() + "-report.json") : fs::path(args.report);
  std::ofstream(report_path) << report.dump(2) << '\n';
  std::printf("\nwrote %s, %s, %s and %s\n", out.string().c_str(), cv_json.string().c_str(),
              dvrk_json.string().c_str(), report_path.string().c_str());
}

struct StereoArgs {
  std::string dataset;
  std::string out;
  std::string board;
  double square_m = 0.0;
  bool rational = false;
};

void runStereo(const StereoArgs& args) {
  const calibration::CaptureSet set = calibration::readCaptureSet(args.dataset);
  const calibration::CheckerboardSpec board = boardOf(set, args.board, args.square_m);
  const camera::StereoRig previous = calibration::readCaptureRig(set);
  Progress progress("sarpd calibrate stereo: corners");
  std::vector<calibration::StereoView> views;
  cv::Size size;
  for (std::size_t j = 0; j < set.images.size(); ++j) {
    if (set.images[j].right.empty())
      throw Error(fmt::format("{}: images[{}] has no right image; stereo calibration needs both",
                              (set.dir / "captures.json").string(), j));
    calibration::StereoView view;
    view.left = cornersIn(set, set.images[j].left, board, size, "the first image");
    view.right = cornersIn(set, set.images[j].right, board, size, "the first image");
    views.push_back(std::move(view));
    progress.update(static_cast<double>(j + 1) / static_cast<double>(set.images.size()));
  }
  calibration::StereoCalibrationOptions options;
  options.rational_model = args.rational;
  const calibration::StereoCalibrationResult r =
      calibration::calibrateStereo(board, size.width, size.height, views, options);
  for (std::size_t v = 0; v < r.reasons.size(); ++v)
    if (!r.reasons[v].empty()) std::printf("view %zu not used: %s\n", v, r.reasons[v].c_str());
  std::printf("%zu of %zu views used; RMS %.3f px (left alone %.3f, right alone %.3f)\n", r.used,
              views.size(), r.rms_px, r.left_rms_px, r.right_rms_px);
  std::printf("%-10s %12s %12s\n", "", "calibrated", "set's rig");
  const auto line = [](const char* name, double a, double b) {
    std::printf("%-10s %12.4f %12.4f\n", name, a, b);
  };
  line("left fx", r.rig.left.K.fx, previous.left.K.fx);
  line("left fy", r.rig.left.K.fy, previous.left.K.fy);
  line("left cx", r.rig.left.K.cx, previous.left.K.cx);
  line("left cy", r.rig.left.K.cy, previous.left.K.cy);
  line("right fx", r.rig.right.K.fx, previous.right.K.fx);
  line("right fy", r.rig.right.K.fy, previous.right.K.fy);
  line("baseline mm", 1e3 * r.rig.baseline(), 1e3 * previous.baseline());

  const fs::path out(args.out);
  fs::create_directories(out);
  const auto [left, right] = camera::cameraInfosFromStereoRig(r.rig, "left", "right");
  camera::writeCameraInfoYaml(out / "left.yaml", left);
  camera::writeCameraInfoYaml(out / "right.yaml", right);
  camera::writeOpenCvStereoCalibration(out / "rig.xml", r.rig, 1e-3);
  std::printf("wrote %s, %s and %s\n", (out / "left.yaml").string().c_str(),
              (out / "right.yaml").string().c_str(), (out / "rig.xml").string().c_str());
}

}  // namespace

void addCalibrateCommands(CLI::App& app) {
  CLI::App* calibrate = app.add_subcommand("calibrate", "calibrations (docs/calibration.md)");
  calibrate->require_subcommand(1);
  auto args = std::make_shared<HandEyeArgs>();
  CLI::App* handeye = calibrate->add_subcommand(
      "handeye", "an arm's hand-eye from a checkerboard on its tool (eq. 9-10)");
  handeye->add_option("DATASET", args->dataset, "capture folder (docs/calibration.md)")->required();
  handeye->add_option("--out", args->out, "the hand-eye YAML to write")->required();
  handeye->add_option("--board", args->board, "COLSxROWS inner corners (default: the set's)");
  handeye->add_option("--square", args->square_m,
                      "the square's side in metres (default: the set's)");
  handeye->add_flag("--left-only", args->left_only,
                    "the left images only (the paper's method), even where the set has right ones");
  handeye->add_option("--report", args->report,
                      "JSON report (default: beside --out, <stem>-report.json)");
  handeye->callback([args] { runHandEye(*args); });

  auto stereo_args = std::make_shared<StereoArgs>();
  CLI::App* stereo = calibrate->add_subcommand(
      "stereo", "the endoscope's stereo calibration from the checkerboard views of a capture set");
  stereo->add_option("DATASET", stereo_args->dataset, "capture folder with left and right images")
      ->required();
  stereo
      ->add_option("--out", stereo_args->out,
                   "folder for left.yaml and right.yaml (ROS camera_info) and rig.xml (OpenCV, mm)")
      ->required();
  stereo->add_option("--board", stereo_args->board, "COLSxROWS inner corners (default: the set's)");
  stereo->add_option("--square", stereo_args->square_m,
                     "the square's side in metres (default: the set's)");
  stereo->add_flag("--rational", stereo_args->rational,
                   "OpenCV's rational model (8 coefficients) instead of plumb_bob");
  stereo->callback([stereo_args] { runStereo(*stereo_args); });
}

}  // namespace sarpd::apps
