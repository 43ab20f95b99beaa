#pragma once

// Cameras the camera tests share (test-only header).
// The da Vinci pair is data/davinci-tooltrack/out_camera_data.xml typed in by hand (M1 D1, M2 D2):
// an SD endoscope with strong barrel distortion. The HD camera has the rational model.

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/camera/stereo_rig.hpp>
#include <sarpd/geometry/so3.hpp>

namespace sarpd::camera::testing {

inline CameraModel daVinciLeft() {
  CameraModel c;
  c.width = 720;
  c.height = 576;
  c.K = {8.5473544723081682e+02, 9.3512673390478210e+02, 3.1927085947812736e+02,
         2.5439946155923977e+02};
  c.D = Distortion::plumbBob(-2.3338846774464198e-01, 1.4803342749343920e-01,
                             -5.8272881006412982e-03, 1.0011214909768740e-03, 0.0);
  return c;
}

inline CameraModel daVinciRight() {
  CameraModel c;
  c.width = 720;
  c.height = 576;
  c.K = {8.4653089466434074e+02, 9.3959694097508543e+02, 3.6945325184767540e+02,
         2.9008968679419598e+02};
  c.D = Distortion::plumbBob(-3.4125631606089685e-01, 6.7544079015203418e-01,
                             -8.4659207300726430e-03, -1.3604671504492842e-02, 0.0);
  return c;
}

/// 1920x1080 with OpenCV's rational model (CALIB_RATIONAL_MODEL): moderate barrel distortion.
inline CameraModel hdRational() {
  CameraModel c;
  c.width = 1920;
  c.height = 1080;
  c.K = {1400.0, 1402.5, 962.3, 537.8};
  c.D = Distortion::rationalPolynomial(-0.28, 0.09, 4e-4, -2e-4, -0.01, 0.05, 0.01, 0.002);
  return c;
}

/// The da Vinci pair with an extrinsic close to the recorded one (R as a rotation vector, T in m).
inline StereoRig daVinciRig() {
  StereoRig rig;
  rig.left = daVinciLeft();
  rig.right = daVinciRight();
  rig.T_right_left.linear() = geometry::so3Exp(geometry::Vec3(0.033, 0.024, -0.006));
  rig.T_right_left.translation() = geometry::Vec3(-5.456e-3, -0.093e-3, -0.418e-3);
  return rig;
}

}  // namespace sarpd::camera::testing
