#pragma once

// The console's checks on each frame that arrives from the robot (issue 10: "never draw a
// prediction from data it has rejected"). A rejected frame is neither displayed nor tracked, and
// its joints never reach the overlay; the display keeps showing the last good frame, marked stale
// on the HUD. The checks are the ones a real endoscope and a real arm can fail:
//   - images that are not the rig's size, not 8-bit BGR or grey, or not both of one type (a
//     misconfigured driver);
//   - a joint or jaw value that is not finite (an encoder or a message corrupted);
//   - a black image (the light source or the camera head gone);
//   - the same images as the last good frame under a new stamp while the arms moved (a frozen
//     capture: a live sensor's noise makes two real frames differ in some pixel; with the arms
//     still, the image agrees with the joints anyway, and a recorded dataset's robot at rest is
//     one still image shown again);
//   - a stamp at or before the last good frame's (a late, reordered or duplicated message).

#include <array>
#include <cstddef>
#include <string_view>

#include <opencv2/core.hpp>

#include <sarpd/console/delayed_frame.hpp>

namespace sarpd::console {

enum class FrameRejection {
  kNone,             ///< accepted
  kBadImages,        ///< empty, not CV_8UC3 or CV_8UC1 (both alike), or not the rig's size
  kNonFiniteJoints,  ///< a joint, setpoint or jaw value is NaN or infinite, or an arm's missing
  kBlack,            ///< either image has every channel mean below black_max_mean
  kFrozen,           ///< both images equal to the last good frame's, the joints not
  kNotNewer,         ///< stamp at or before the last good frame's
};
inline constexpr std::size_t kFrameRejectionCount = 6;

/// "accepted", "bad images", "non-finite joints", "black", "frozen", "not newer".
[[nodiscard]] std::string_view toString(FrameRejection r);

struct FrameCheckOptions {
  /// Every channel mean (0-255) below this in either image is a black frame. The simulated and the
  /// recorded da Vinci endoscope images have means of 60-160; the dark corners of a vignetted
  /// image do not bring a whole image below 8.
  double black_max_mean = 8.0;
  void validate() const;
};

/// Inputs the console refused (metrics.json's faults.rejected_inputs).
struct RejectedInputs {
  std::array<std::size_t, kFrameRejectionCount> frames{};  ///< by FrameRejection; [kNone] is 0
  /// Master commands with a non-finite target: the arm's last good target was sent instead.
  std::size_t master_commands = 0;
  /// Camera commands with non-finite joints (Console::camera): not sent.
  std::size_t camera_commands = 0;
  [[nodiscard]] std::size_t total() const;
};

/// The first check `frame` fails, or kNone. `last_good`: the last accepted frame (nullptr before
/// any); `arms`: the number of arms the console drives; `image_size`: the rig's.
[[nodiscard]] FrameRejection checkFrame(const DelayedFrame& frame, const DelayedFrame* last_good,
                                        std::size_t arms, cv::Size image_size,
                                        const FrameCheckOptions& options = {});

}  // namespace sarpd::console
