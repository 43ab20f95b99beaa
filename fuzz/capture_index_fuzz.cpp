// A hand-eye capture set (docs/calibration.md), as `sarpd calibrate` reads it. Input: its text
// files as one multi-file input (captures.json, joints.csv, ground_truth.json, rig.xml). The
// images it names must lie inside its folder.
#include <sarpd/calibration/capture_set.hpp>

#include "support/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = sarpd::fuzz;
  const auto dir = fz::freshScratchFolder("captures");
  fz::writeFiles(dir, fz::asText(data, size));
  fz::expectOnlySarpdErrors([&] {
    const sarpd::calibration::CaptureSet set = sarpd::calibration::readCaptureSet(dir);
    fz::check(set.images.size() == set.joints.size() && set.joints.size() == set.jaws.size(),
              "one joint vector and one jaw per image");
    for (const auto& image : set.images)
      for (const auto& p : {image.left, image.right}) {
        fz::check(!p.is_absolute(), "image paths are relative");
        for (const auto& part : p)
          fz::check(part != "..", "image paths stay in the folder");
      }
    (void)sarpd::calibration::readCaptureRig(set);
  });
  fz::expectOnlySarpdErrors([&] { (void)sarpd::calibration::readCaptureTruth(dir); });
  return 0;
}
