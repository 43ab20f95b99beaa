// A recorded dataset (docs/datasets.md), as `sarpd replay` and `sarpd track` read it. Input: the
// dataset's text files as one multi-file input (index.json, robot.json, ground_truth.json,
// commands.json, rig.xml: "--- <name>" before each); the images are fixed (fuzz/data/dataset).
// Every file a dataset that reads names lies inside its folder.
#include <algorithm>
#include <filesystem>

#include <sarpd/sim/dataset.hpp>

#include "support/fuzz_support.hpp"

namespace {

void checkInside(const std::filesystem::path& dir, const std::filesystem::path& file) {
  if (file.empty()) return;
  const auto real = std::filesystem::weakly_canonical(file);
  const auto real_dir = std::filesystem::weakly_canonical(dir);
  const auto [d, f] = std::mismatch(real_dir.begin(), real_dir.end(), real.begin(), real.end());
  sarpd::fuzz::check(d == real_dir.end(), "a file the dataset names is inside its folder");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = sarpd::fuzz;
  const auto dir = fz::freshScratchFolder("dataset");
  fz::linkFolderInto(fz::dataDir("dataset"), dir);
  fz::writeFiles(dir, fz::asText(data, size));
  fz::expectOnlySarpdErrors([&] {
    const sarpd::sim::Dataset d = sarpd::sim::readDataset(dir);
    for (const auto& f : d.frames) {
      checkInside(dir, f.left);
      checkInside(dir, f.right);
      checkInside(dir, f.tool_masks);
    }
    if (!d.frames.empty()) (void)sarpd::sim::loadFrame(d, d.frames.front());
  });
  return 0;
}
