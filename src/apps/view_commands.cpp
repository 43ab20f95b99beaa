// `sarpd view`: the simulator driven live by a person (issue 9, docs/viewer.md).

#include <memory>
#include <string>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/viewer/viewer_app.hpp>

#include "commands.hpp"

namespace sarpd::apps {

namespace {

struct ViewArgs {
  viewer::ViewerAppOptions app;
  std::string layout = "side-by-side";
  std::string image_size = "360x288";
  std::string calibration = davinciCalibrationFile();
  bool no_prediction = false;
  bool no_tracking = false;
  bool no_panel = false;
  double l_thresh_mm = 5.3;
};

render::OutputLayout parseLayout(const std::string& name) {
  if (name == "side-by-side") return render::OutputLayout::kSideBySide;
  if (name == "anaglyph") return render::OutputLayout::kAnaglyph;
  if (name == "left") return render::OutputLayout::kLeftOnly;
  throw Error(fmt::format("--layout: \"{}\" is not side-by-side, anaglyph or left", name));
}

void runView(ViewArgs& args) {
  viewer::ViewerAppOptions o = args.app;
  o.layout = parseLayout(args.layout);
  const cv::Size size = parseSize(args.image_size, "--image-size");
  o.session.image_width = size.width;
  o.session.image_height = size.height;
  o.session.calibration = args.calibration;
  o.session.prediction = !args.no_prediction;
  o.session.tracking = !args.no_tracking;
  o.session.opacity.l_thresh_m = 1e-3 * args.l_thresh_mm;
  o.panel = !args.no_panel;
  // A condition named like sarpd-d1 sets the delay and the prediction (runViewer).
  viewer::runViewer(o);
}

}  // namespace

void addViewCommands(CLI::App& app) {
  auto args = std::make_shared<ViewArgs>();
  CLI::App* sub = app.add_subcommand(
      "view",
      "drive the simulated peg transfer yourself under delay, with the stereo AR predictive "
      "display, an ImGui panel and study trials (docs/viewer.md)");
  sub->add_option("--delay", args->app.session.delay_s, "round-trip delay d in seconds")
      ->capture_default_str();
  sub->add_flag("--no-prediction", args->no_prediction, "start with the prediction off");
  sub->add_flag("--no-tracking", args->no_tracking,
                "start with the tracker off (the calibrated hand-eye)");
  sub->add_option("--layout", args->layout, "side-by-side, anaglyph or left")
      ->capture_default_str();
  sub->add_option("--image-size", args->image_size, "the endoscope's image size WIDTHxHEIGHT")
      ->capture_default_str();
  sub->add_option("--window-scale", args->app.window_scale, "window size over the display's")
      ->capture_default_str();
  sub->add_option("--calibration", args->calibration,
                  "OpenCV stereo calibration (default: the recorded da Vinci rig)");
  addSeedOption(*sub, args->app.session.seed, "hand-eye error directions, noise");
  sub->add_option("--handeye-error-mm", args->app.session.handeye_error_mm,
                  "calibration error, translation")
      ->capture_default_str();
  sub->add_option("--handeye-error-deg", args->app.session.handeye_error_deg,
                  "calibration error, rotation")
      ->capture_default_str();
  sub->add_option("--l-thresh-mm", args->l_thresh_mm, "opacity threshold of eq. 8")
      ->capture_default_str();
  sub->add_option("--alpha-max", args->app.session.opacity.alpha_max, "largest opacity of eq. 8")
      ->capture_default_str();
  sub->add_option("--r", args->app.session.opacity.r_per_m, "opacity slope of eq. 8, 1/m")
      ->capture_default_str();
  sub->add_option("--trials", args->app.session.trials_csv,
                  "trials CSV the panel's trials are appended to (docs/study.md)");
  sub->add_option("--participant", args->app.participant, "the trial panel's participant");
  sub->add_option("--condition", args->app.condition,
                  "the trial panel's condition, e.g. sarpd-d1 (sets --delay and --no-prediction)");
  sub->add_option("--duration", args->app.duration_s, "close after this many seconds (0: never)");
  sub->add_option("--log", args->app.log, "write each frame, key and task event as JSON lines");
  sub->add_option("--screenshot", args->app.screenshot,
                  "at the end, save the window as it shows (PNG)");
  sub->add_flag("--no-panel", args->no_panel, "start with the panel hidden (F1 shows it)");
  sub->callback([args] { runView(*args); });
}

}  // namespace sarpd::apps
