#pragma once

// `sarpd view` (issue 9): the live session (viewer_session.hpp) in a GLFW window, driven by a
// person at the keyboard, mouse or a gamepad, with an ImGui panel for the delay, prediction,
// tracking, the opacity parameters, the display layout and the study's trials.

#include <filesystem>
#include <optional>
#include <string>

#include <sarpd/render/render_options.hpp>
#include <sarpd/viewer/viewer_session.hpp>

namespace sarpd::viewer {

struct ViewerAppOptions {
  ViewerOptions session;
  /// kSideBySide (one eye per half, for a stereo viewer or cross-eyed fusion) or kAnaglyph
  /// (red-cyan glasses); kLeftOnly for one eye.
  render::OutputLayout layout = render::OutputLayout::kSideBySide;
  double window_scale = 2.0;  ///< the window is the layout's size times this
  double duration_s = 0.0;    ///< close after this long (wall clock); 0: when the window closes
  /// Each displayed frame, key and task event as one JSON line (for tests and analysis).
  std::filesystem::path log;
  /// At the end, the window as it would show next (PNG): for docs and tests.
  std::filesystem::path screenshot;
  bool panel = true;        ///< show the ImGui panel at the start (F1 toggles it)
  std::string participant;  ///< the trial panel's presets
  std::string condition;
  /// Throws sarpd::Error::inOptions("ViewerAppOptions", field, ...).
  void validate() const;
};

/// What a study condition's name says about the display: "[no-]sarpd-d<seconds>" (e.g.
/// "sarpd-d1" = prediction on, 1 s round trip; "no-sarpd-d0" = off, no delay). Nothing for
/// another name.
struct ConditionSettings {
  bool prediction = true;
  double delay_s = 0.0;
};
[[nodiscard]] std::optional<ConditionSettings> conditionSettings(const std::string& condition);

/// Opens the window and runs until it is closed (or duration_s). Throws sarpd::Error when there
/// is no display or bad options.
void runViewer(const ViewerAppOptions& options);

}  // namespace sarpd::viewer
