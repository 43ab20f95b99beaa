#pragma once

// OpenCV FileStorage stereo calibrations (XML or YAML), as written by OpenCV's stereo_calib
// sample and by the da Vinci tool tracker (data/davinci-tooltrack/out_camera_data.xml):
//   image_Width, image_Height     image size (both cameras)
//   M1, D1, M2, D2                left and right camera matrix and distortion (4, 5 or 8 coeffs)
//   R, T                          right-from-left extrinsics: p_right = R p_left + T, T in the
//                                 file's length unit (the calibration board's: mm for da Vinci)

#include <filesystem>

#include <sarpd/camera/stereo_rig.hpp>

namespace sarpd::camera {

/// Reads the rig; T is multiplied by metres_per_unit (1e-3 for a file in millimetres). Any
/// problem (missing file, malformed XML/YAML, a missing field, a wrong matrix size, a non-numeric,
/// NaN or infinite value, skew, an R that is not a rotation, a zero baseline) throws sarpd::Error
/// with one line naming the file and the field, e.g. "calib.xml: M1.data: expected 9 numbers,
/// got 8". Throws when metres_per_unit is not finite and positive.
[[nodiscard]] StereoRig readOpenCvStereoCalibration(const std::filesystem::path& path,
                                                    double metres_per_unit);

/// Writes image_Width, image_Height, M1, D1, M2, D2, R, T (T divided by metres_per_unit) with
/// cv::FileStorage; the extension chooses XML (.xml) or YAML (.yml, .yaml). D has 5 coefficients
/// (plumb_bob, and none as 5 zeros) or 8 (rational_polynomial). Numbers keep 17 significant
/// digits, so reading the file back gives the same rig. Both cameras must have the same size.
void writeOpenCvStereoCalibration(const std::filesystem::path& path, const StereoRig& rig,
                                  double metres_per_unit);

}  // namespace sarpd::camera
