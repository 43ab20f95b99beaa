// The rule by which a region search's candidate replaces a tool's estimate (stage 2).

#include "acquisition_choice.hpp"

#include <gtest/gtest.h>

#include <sarpd/tracking/hand_eye_tracker.hpp>
#include <sarpd/tracking/tool_acquisition.hpp>

namespace sarpd::tracking {
namespace {

SilhouetteScore scored(double nats, double normalised, int px, int ignored_px = 0) {
  return {.score = nats, .silhouette_px = px, .ignored_px = ignored_px, .normalised = normalised};
}

ToolAcquisitionCandidate candidate(const SilhouetteScore& s, double objective) {
  return {.T_cam_base = geometry::Pose::Identity(), .score = s, .objective = objective};
}

// A search whose calibration scored low, with a nats chain's and a share chain's best.
ToolAcquisitionResult search(const SilhouetteScore& nats, double nats_objective,
                             const SilhouetteScore& share, double share_objective) {
  ToolAcquisitionResult r;
  r.candidates = {candidate(nats, nats_objective), candidate(share, share_objective)};
  r.prior = scored(10.0, 0.05, 900);
  return r;
}

const SilhouetteScore kEstimate = scored(20.0, 0.1, 800);  // the estimate's own score

TEST(ChooseAcquisition, TheNatsChainsBestWhenItPassesWhateverTheShareChainScored) {
  const TrackerAcquisitionOptions o;
  const ToolAcquisitionResult r =
      search(scored(300.0, 0.45, 2000), 250.0, scored(900.0, 0.9, 5000), 850.0);
  EXPECT_EQ(detail::chooseAcquisition(r, kEstimate, TrackStatus::kInitialising, o),
            &r.candidates[0]);
}

TEST(ChooseAcquisition, TheShareChainsBestOnlyAboveItsOwnFloor) {
  TrackerAcquisitionOptions o;
  o.min_score = 0.4;
  o.share_min_score = 0.5;
  // The nats chain's best fails (its normalised score is below min_score).
  const SilhouetteScore failing = scored(300.0, 0.3, 9000);
  const ToolAcquisitionResult above = search(failing, 250.0, scored(200.0, 0.55, 2300), 150.0);
  EXPECT_EQ(detail::chooseAcquisition(above, kEstimate, TrackStatus::kInitialising, o),
            &above.candidates[1]);
  // Between min_score and share_min_score: the nats chain's would be taken there, not the
  // share chain's.
  const ToolAcquisitionResult between = search(failing, 250.0, scored(200.0, 0.45, 2300), 150.0);
  EXPECT_EQ(detail::chooseAcquisition(between, kEstimate, TrackStatus::kInitialising, o), nullptr);
  o.share_min_score = 0.4;
  EXPECT_EQ(detail::chooseAcquisition(between, kEstimate, TrackStatus::kInitialising, o),
            &between.candidates[1]);
}

TEST(ChooseAcquisition, EachTestRefusesACandidate) {
  const TrackerAcquisitionOptions o;  // min_pixels 240, min_gain 0.1, max_ignored_share 0.25
  const auto only = [](const SilhouetteScore& s) {
    ToolAcquisitionResult r;
    r.candidates = {candidate(s, s.score)};
    r.prior = scored(10.0, 0.05, 900);
    return r;
  };
  const ToolAcquisitionResult good = only(scored(200.0, 0.6, 2000));
  EXPECT_EQ(detail::chooseAcquisition(good, kEstimate, TrackStatus::kInitialising, o),
            &good.candidates[0]);
  // Too few pixels in view.
  const ToolAcquisitionResult small = only(scored(200.0, 0.6, 200));
  EXPECT_EQ(detail::chooseAcquisition(small, kEstimate, TrackStatus::kInitialising, o), nullptr);
  // Over a quarter of it on a tracked tool's (ignored) pixels: 700 of 2,700.
  const ToolAcquisitionResult on_other = only(scored(200.0, 0.6, 2000, 700));
  EXPECT_EQ(detail::chooseAcquisition(on_other, kEstimate, TrackStatus::kInitialising, o), nullptr);
  const ToolAcquisitionResult beside_other = only(scored(200.0, 0.6, 2000, 600));
  EXPECT_EQ(detail::chooseAcquisition(beside_other, kEstimate, TrackStatus::kInitialising, o),
            &beside_other.candidates[0]);
  // No better than the estimate, in nats or by min_gain in the normalised score.
  EXPECT_EQ(
      detail::chooseAcquisition(good, scored(250.0, 0.3, 2000), TrackStatus::kInitialising, o),
      nullptr);
  EXPECT_EQ(
      detail::chooseAcquisition(good, scored(20.0, 0.55, 2000), TrackStatus::kInitialising, o),
      nullptr);
  // No better than the calibration.
  ToolAcquisitionResult below_prior = good;
  below_prior.prior = scored(20.0, 0.55, 2000);
  EXPECT_EQ(detail::chooseAcquisition(below_prior, kEstimate, TrackStatus::kInitialising, o),
            nullptr);
}

TEST(ChooseAcquisition, NothingFromASearchWithoutCandidates) {
  const ToolAcquisitionResult none;
  EXPECT_EQ(
      detail::chooseAcquisition(none, kEstimate, TrackStatus::kLost, TrackerAcquisitionOptions{}),
      nullptr);
}

// Tuning seed 2's flap (docs/tracking.md): PSM1 lost behind it, its lock showing 6,095 px, the
// share chain's best 3,104 px elsewhere at 0.508. Refused for a lost tool; taken for one
// initialising, whose estimate is no lock.
TEST(ChooseAcquisition, ALostToolsShareCandidateMustShowAsMuchOfItAsItsLock) {
  TrackerAcquisitionOptions o;  // lost_min_view_share 0.8
  const SilhouetteScore lock = scored(40.0, 0.031, 6000, 95);
  const SilhouetteScore failing = scored(300.0, 0.19, 37000);  // the nats chain's best
  const ToolAcquisitionResult behind_flap =
      search(failing, 250.0, scored(220.0, 0.508, 3104), 200.0);
  EXPECT_EQ(detail::chooseAcquisition(behind_flap, lock, TrackStatus::kLost, o), nullptr);
  EXPECT_EQ(detail::chooseAcquisition(behind_flap, lock, TrackStatus::kInitialising, o),
            &behind_flap.candidates[1]);
  // 80 % of the lock's 6,095 px in view is 4,876: at the floor it passes, below it fails.
  const ToolAcquisitionResult at_floor = search(failing, 250.0, scored(220.0, 0.6, 4876), 200.0);
  EXPECT_EQ(detail::chooseAcquisition(at_floor, lock, TrackStatus::kLost, o),
            &at_floor.candidates[1]);
  const ToolAcquisitionResult below_floor =
      search(failing, 250.0, scored(220.0, 0.6, 4800, 75), 200.0);
  EXPECT_EQ(detail::chooseAcquisition(below_floor, lock, TrackStatus::kLost, o), nullptr);
  EXPECT_TRUE(
      detail::showsAsMuchAsTheLostLock(at_floor.candidates[1], lock, TrackStatus::kLost, o));
  EXPECT_FALSE(
      detail::showsAsMuchAsTheLostLock(below_floor.candidates[1], lock, TrackStatus::kLost, o));
  // 0 turns the test off.
  o.lost_min_view_share = 0.0;
  EXPECT_EQ(detail::chooseAcquisition(behind_flap, lock, TrackStatus::kLost, o),
            &behind_flap.candidates[1]);
}

// The nats chain's score grows with what it explains, so its best is not held to the lock's view
// (tuning seed 9, docs/tracking.md).
TEST(ChooseAcquisition, ALostToolsNatsCandidateIsNotHeldToItsLocksView) {
  const TrackerAcquisitionOptions o;
  const SilhouetteScore lock = scored(40.0, 0.06, 26000);
  const ToolAcquisitionResult r =
      search(scored(300.0, 0.43, 15000), 250.0, scored(220.0, 0.6, 3000), 200.0);
  EXPECT_EQ(detail::chooseAcquisition(r, lock, TrackStatus::kLost, o), &r.candidates[0]);
}

}  // namespace
}  // namespace sarpd::tracking
