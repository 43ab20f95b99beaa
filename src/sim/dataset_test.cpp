#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sarpd/camera/opencv_stereo_file.hpp>
#include <sarpd/common/data_dir.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/sim/dataset.hpp>
#include <sarpd/sim/dataset_recorder.hpp>
#include <sarpd/sim/lockstep_pipeline.hpp>
#include <sarpd/sim/scenario.hpp>
#include <sarpd/sim/world_look_json.hpp>
#include <sarpd/testing/errors.hpp>
#include <sarpd/testing/files.hpp>

namespace sarpd::sim {
namespace {

namespace fs = std::filesystem;

const std::string kCalibration = sarpd::davinciCalibrationFile();

RecordOptions shortRecording() {
  RecordOptions o;
  o.duration_s = 1.6;
  o.seed = 5;
  o.calibration = kCalibration;
  return o;
}

/// One short peg-transfer recording for the whole suite (recording renders every frame).
class RecordedDataset : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One folder per process: CTest runs each test in a process of its own, in parallel.
    dir_ = new fs::path(fs::path(::testing::TempDir()) / "sarpd_tests" /
                        ("dataset_suite_" + std::to_string(getpid())));
    fs::remove_all(*dir_);
    fs::create_directories(dir_->parent_path());
    result_ = new RecordResult(recordDataset(shortRecording(), *dir_ / "peg"));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete result_;
    delete dir_;
  }
  /// A copy of the recording to damage.
  static fs::path copy(const fs::path& to) {
    fs::copy(*dir_ / "peg", to, fs::copy_options::recursive);
    return to;
  }
  static fs::path* dir_;
  static RecordResult* result_;
};
fs::path* RecordedDataset::dir_ = nullptr;
RecordResult* RecordedDataset::result_ = nullptr;

TEST_F(RecordedDataset, RecordWritesEveryFileAndReadsBack) {
  const fs::path d = *dir_ / "peg";
  EXPECT_EQ(result_->dir, d);
  EXPECT_EQ(result_->frames, 49u);     // 0 .. 1.6 s at 30 Hz
  EXPECT_EQ(result_->commands, 161u);  // 0 .. 1.6 s at 100 Hz
  EXPECT_FALSE(fs::exists(*dir_ / "peg.partial"));
  for (const char* f :
       {"index.json", "rig.xml", "robot.json", "commands.json", "ground_truth.json",
        "frames/rest_left.png", "frames/000048_right.png", "truth/000000_tools.png"})
    EXPECT_TRUE(fs::is_regular_file(d / f)) << f;
  const Dataset ds = readDataset(d);
  EXPECT_EQ(ds.scenario, "peg-transfer");
  EXPECT_EQ(ds.seed, 5u);
  ASSERT_EQ(ds.frames.size(), 49u);
  ASSERT_EQ(ds.commands.size(), 161u);
  ASSERT_EQ(ds.world.arms.size(), 2u);
  EXPECT_EQ(ds.duration, teleop::secondsToNs(1.6));
  // The calibrated hand-eye is 8 mm / 4 deg from the true one (the defaults).
  const Pose T_error =
      ds.world.arms[0].T_cam_base_calibrated.inverse() * ds.world.arms[0].T_cam_base_true;
  EXPECT_NEAR(T_error.translation().norm(), 8e-3, 1e-9);
  EXPECT_NEAR(Eigen::AngleAxisd(T_error.linear()).angle(), 4.0 * M_PI / 180.0, 1e-9);
  // The masks come back as they were: some tool pixels in the first frame.
  const RobotFrame f = loadFrame(ds, ds.frames.front());
  EXPECT_EQ(f.left.size(), cv::Size(720, 576));
  ASSERT_EQ(f.truth.tool_masks_left.size(), 2u);
  EXPECT_GT(
      cv::countNonZero(f.truth.tool_masks_left[0]) + cv::countNonZero(f.truth.tool_masks_left[1]),
      0);
}

// The round trip: the console side replayed on the recording with the delay gives the same
// metrics.json, byte for byte, as the demo with that seed and delay (tracking off; with the
// tracker on see the next test).
TEST_F(RecordedDataset, ReplayGivesTheDemosMetrics) {
  PipelineOptions demo;
  demo.tracking = false;
  demo.duration_s = 1.6;
  demo.seed = 5;
  demo.delay_s = 1.0;  // d/2 a whole number of frame periods (docs/datasets.md)
  demo.warmup_s = 0.0;
  demo.calibration = kCalibration;
  PipelineOptions replay = demo;
  replay.dataset = *dir_ / "peg";
  replay.seed = 99;         // ignored: the dataset's
  replay.calibration = "";  // ignored: the dataset's rig
  const PipelineResult a = runLockstep(demo);
  const PipelineResult b = runLockstep(replay);
  EXPECT_EQ(a.frames.size(), b.frames.size());
  EXPECT_EQ(metricsJson(a.summary, a.run).dump(2), metricsJson(b.summary, b.run).dump(2));
  ASSERT_TRUE(b.summary.prediction_iou.all.has_value());
  EXPECT_GT(b.summary.kinematics_only_tip_error.all->mean, 1e-3);
  // With the tracker on, replay and demo track alike, but not to the last digit: the tracked tip
  // error means were 0.05 mm apart in a Release build, 0.4 um in Debug (the tracker's
  // thresholded decisions amplify tiny input differences), so no byte-for-byte comparison here.
  {
    PipelineOptions tracked_demo = demo;
    tracked_demo.tracking = true;
    PipelineOptions tracked_replay = replay;
    tracked_replay.tracking = true;
    const PipelineResult c = runLockstep(tracked_demo);
    const PipelineResult d = runLockstep(tracked_replay);
    ASSERT_TRUE(c.summary.tracking_tip_error.all.has_value());
    ASSERT_TRUE(d.summary.tracking_tip_error.all.has_value());
    EXPECT_NEAR(c.summary.tracking_tip_error.all->mean, d.summary.tracking_tip_error.all->mean,
                2e-4);
    EXPECT_LT(d.summary.tracking_tip_error.all->mean,
              0.5 * d.summary.kinematics_only_tip_error.all->mean);
  }
  // Another delay is another run: the metrics differ.
  replay.delay_s = 0.4;
  const PipelineResult c = runLockstep(replay);
  EXPECT_NE(metricsJson(b.summary, b.run).dump(2), metricsJson(c.summary, c.run).dump(2));
}

// A realistic world's recording (issue 29) keeps what the world was: the setpoints beside the
// measured joints, the robot's kinematic errors and the camera's true rig in the ground truth
// (the console's rig.xml stays the calibration), so that its replay scores as the demo does. Not
// to the last digit: the encoders' noise is drawn per frame taken, and the demo's robot takes d/2
// of frames at rest before the first command that the recording does not.
TEST_F(RecordedDataset, ARealisticWorldRecordsItsSetpointsErrorsAndTrueRig) {
  RecordOptions rec = shortRecording();
  rec.duration_s = 1.2;
  rec.world.kind = WorldKind::kRealistic;
  const fs::path out = *dir_ / "realistic";
  (void)recordDataset(rec, out);
  const Dataset ds = readDataset(out);
  EXPECT_EQ(ds.world.kind, WorldKind::kRealistic);
  ASSERT_FALSE(ds.frames.empty());
  ASSERT_EQ(ds.frames.back().q_setpoint.size(), 2U);
  EXPECT_NE(ds.frames.back().q_setpoint[0], ds.frames.back().q[0]) << "the slave lags";
  EXPECT_TRUE(fs::is_regular_file(out / "truth" / "rig_true.xml"));
  EXPECT_FALSE(ds.world.rig == ds.world.rig_calibrated);
  ScenarioOptions so;
  so.seed = rec.seed;
  so.calibration = kCalibration;
  so.world = rec.world;
  const Scenario s = makeScenario(so);
  EXPECT_EQ(ds.world.rig_calibrated.left.K.fx, s.world.rig_calibrated.left.K.fx);
  EXPECT_EQ(ds.world.rig.left.K.fx, s.world.rig.left.K.fx);
  for (std::size_t a = 0; a < 2; ++a) {
    ASSERT_TRUE(ds.world.arms[a].kinematic_errors.has_value());
    EXPECT_EQ(ds.world.arms[a].kinematic_errors->joint_offset,
              s.world.arms[a].kinematic_errors->joint_offset);
    EXPECT_EQ(ds.world.arms[a].kinematic_errors->tip_length,
              s.world.arms[a].kinematic_errors->tip_length);
    EXPECT_TRUE(ds.world.arms[a].kinematic_errors->wrist_coupling.isApprox(
        s.world.arms[a].kinematic_errors->wrist_coupling, 0.0));
  }
  PipelineOptions demo;
  demo.tracking = false;
  demo.duration_s = rec.duration_s;
  demo.seed = rec.seed;
  demo.warmup_s = 0.0;
  demo.calibration = kCalibration;
  demo.world = rec.world;
  PipelineOptions replay = demo;
  replay.dataset = out;
  const PipelineResult a = runLockstep(demo);
  const PipelineResult b = runLockstep(replay);
  EXPECT_EQ(a.frames.size(), b.frames.size());
  ASSERT_TRUE(a.summary.prediction_iou.all && b.summary.prediction_iou.all);
  EXPECT_NEAR(a.summary.prediction_iou.all->mean, b.summary.prediction_iou.all->mean, 1e-3);
  EXPECT_NEAR(a.summary.kinematics_only_tip_error.all->mean,
              b.summary.kinematics_only_tip_error.all->mean, 10e-6);
  EXPECT_NEAR(a.summary.prediction_tip_error.all->mean, b.summary.prediction_tip_error.all->mean,
              10e-6);
  ASSERT_TRUE(a.run.world && b.run.world);
  EXPECT_EQ(b.run.world->name, "realistic");
  ASSERT_TRUE(a.run.world->kinematic_tip_error_rms && b.run.world->kinematic_tip_error_rms);
  EXPECT_NEAR(*a.run.world->kinematic_tip_error_rms, *b.run.world->kinematic_tip_error_rms, 10e-6);
  ASSERT_TRUE(a.run.world->lens_reprojection_shift_px && b.run.world->lens_reprojection_shift_px);
  EXPECT_NEAR(*a.run.world->lens_reprojection_shift_px, *b.run.world->lens_reprojection_shift_px,
              1e-3);
  // The drawn look travels in the ground truth: the replay reports the demo's world.look.
  ASSERT_TRUE(a.run.world->look && b.run.world->look);
  EXPECT_EQ(b.run.world->look->background, a.run.world->look->background);
  EXPECT_EQ(b.run.world->look->light_temperature_k, a.run.world->look->light_temperature_k);
  EXPECT_EQ(b.run.world->look->noise_sigma, a.run.world->look->noise_sigma);
  EXPECT_EQ(b.run.world->look->jpeg_quality, a.run.world->look->jpeg_quality);
  EXPECT_EQ(b.run.world->look->auto_exposure, a.run.world->look->auto_exposure);
}

// The look's JSON is read back to the bit, and a damaged entry names its field.
TEST(WorldLookJson, RoundTripsAndNamesABadField) {
  LookOptions options;
  const WorldLook look = drawWorldLook(options, 17);
  const std::string file = "ground_truth.json";
  const json_fields::Place at{file, "world.look"};
  const WorldLook back = readWorldLook(worldLookJson(look), at);
  EXPECT_EQ(back.background, look.background);
  EXPECT_EQ(back.bench_grey, look.bench_grey);
  EXPECT_EQ(back.light_temperature_k, look.light_temperature_k);
  EXPECT_EQ(back.light_intensity, look.light_intensity);
  EXPECT_TRUE(back.light_colour.isApprox(look.light_colour, 0.0F));
  EXPECT_EQ(back.metal_shininess, look.metal_shininess);
  EXPECT_EQ(back.haze_density, look.haze_density);
  EXPECT_EQ(back.blur_sigma_px, look.blur_sigma_px);
  EXPECT_EQ(back.noise_sigma, look.noise_sigma);
  EXPECT_EQ(back.jpeg_quality, look.jpeg_quality);
  EXPECT_EQ(back.auto_exposure, look.auto_exposure);
  EXPECT_EQ(back.auto_exposure_target, look.auto_exposure_target);
  nlohmann::json bad = worldLookJson(look);
  bad["background"] = "carpet";
  const std::string background_error = testing::errorOf([&] { (void)readWorldLook(bad, at); });
  EXPECT_THAT(background_error, ::testing::HasSubstr("world.look.background"));
  EXPECT_THAT(background_error, ::testing::HasSubstr("carpet"));
  bad = worldLookJson(look);
  bad["jpeg_quality"] = 90.5;
  EXPECT_THAT(testing::errorOf([&] { (void)readWorldLook(bad, at); }),
              ::testing::HasSubstr("world.look.jpeg_quality"));
}

// A real robot's recording (a converted ROS bag, docs/ros.md) has no ground truth: the recording
// above written again without it replays to the same display and opacities, with no accuracy
// metric.
// A grey camera's dataset keeps its images grey, and replays through the console as they are.
TEST_F(RecordedDataset, AGreyCamerasImagesStayGreyFromRecordToReplay) {
  RecordOptions rec = shortRecording();
  rec.duration_s = 2.0;
  rec.world.image_mode = ImageMode::kGrey;
  const fs::path out = *dir_ / "grey";
  (void)recordDataset(rec, out);
  const Dataset ds = readDataset(out);
  ASSERT_FALSE(ds.frames.empty());
  const RobotFrame frame = loadFrame(ds, ds.frames.back());
  EXPECT_EQ(frame.left.type(), CV_8UC1);
  EXPECT_EQ(frame.right.type(), CV_8UC1);
  PipelineOptions o;
  o.dataset = out;
  o.duration_s = 3600.0;
  o.delay_s = 0.4;
  o.warmup_s = 0.0;
  o.tracking = true;
  const PipelineResult r = runLockstep(o);
  ASSERT_TRUE(r.summary.prediction_iou.all && r.summary.tracking_share);
  EXPECT_GT(r.summary.prediction_iou.all->mean, 0.5);
  EXPECT_GT(*r.summary.tracking_share, 0.0) << "the tracker measured nothing in grey images";
}

// Issue 31: a recording with the tissue fold keeps its shape in the ground truth, so that a
// replay draws it again for the tissue's scores; a damaged shape names the field.
TEST_F(RecordedDataset, ATissueFoldIsRecordedAndReadBack) {
  RecordOptions rec = shortRecording();
  rec.duration_s = 0.3;
  rec.image_width = 360;
  rec.image_height = 288;
  TissueFoldShape fold;
  fold.centre_x_m = 0.03;
  fold.height_m = 0.035;
  rec.tissue_fold = fold;
  const fs::path out = *dir_ / "fold";
  (void)recordDataset(rec, out);
  const Dataset ds = readDataset(out);
  ASSERT_TRUE(ds.world.tissue_fold);
  EXPECT_DOUBLE_EQ(ds.world.tissue_fold->centre_x_m, 0.03);
  EXPECT_DOUBLE_EQ(ds.world.tissue_fold->height_m, 0.035);
  EXPECT_EQ(ds.world.tissue_fold->segments, fold.segments);
  ASSERT_EQ(ds.world.scene.T_cam_fold.size(), 1U);
  EXPECT_FALSE(ds.world.scene_meshes.fold.empty());
  const geometry::Pose expected = ds.world.scene.T_cam_board * boardFromFold(fold);
  EXPECT_LT((ds.world.scene.T_cam_fold[0].matrix() - expected.matrix()).norm(), 1e-12);
  EXPECT_FALSE(readDataset(*dir_ / "peg").world.tissue_fold);

  // A fold of no height is refused, naming the file and the field.
  const fs::path bad = *dir_ / "fold-bad";
  fs::copy(out, bad, fs::copy_options::recursive);
  nlohmann::json truth = nlohmann::json::parse(std::ifstream(bad / "ground_truth.json"));
  truth["scene"]["tissue_fold"]["height_m"] = 0.0;
  std::ofstream(bad / "ground_truth.json") << truth.dump();
  const std::string message = testing::errorOf([&] { (void)readDataset(bad); });
  EXPECT_NE(message.find("tissue_fold"), std::string::npos) << message;
  EXPECT_NE(message.find("height_m"), std::string::npos) << message;
}

TEST_F(RecordedDataset, WithoutGroundTruthReplaysWithoutAccuracyMetrics) {
  const Dataset full = readDataset(*dir_ / "peg");
  const fs::path out = *dir_ / "recorded";
  DatasetInfo info;
  info.scenario = kRecordedScenario;
  info.seed = full.seed;
  info.frame_rate_hz = full.frame_rate_hz;
  info.control_rate_hz = full.control_rate_hz;
  info.ground_truth = false;
  {
    WorldSetup world = full.world;
    world.scenario = kRecordedScenario;
    world.scene_meshes = {};
    world.scene = {};
    DatasetWriter writer(out, info, world);
    RobotFrame rest = loadFrame(full, full.rest);
    rest.truth = {};
    writer.addRestFrame(rest);
    for (const DatasetFrame& f : full.frames) {
      RobotFrame frame = loadFrame(full, f);
      frame.truth = {};
      writer.addFrame(frame);
    }
    for (const ConsoleCommand& c : full.commands)
      writer.addCommand(c);
    (void)writer.finish(full.duration);
  }
  EXPECT_FALSE(fs::exists(out / "ground_truth.json"));
  EXPECT_FALSE(fs::exists(out / "truth"));
  const Dataset ds = readDataset(out);
  EXPECT_FALSE(ds.ground_truth);
  EXPECT_EQ(ds.scenario, kRecordedScenario);
  ASSERT_EQ(ds.frames.size(), full.frames.size());
  EXPECT_TRUE(ds.frames[0].q_true.empty());
  EXPECT_TRUE(ds.frames[0].tool_masks.empty());
  // Unknown, so the calibrated one (nothing reads it).
  EXPECT_TRUE(ds.world.arms[0].T_cam_base_true.isApprox(ds.world.arms[0].T_cam_base_calibrated));
  const RobotFrame f = loadFrame(ds, ds.frames[3]);
  EXPECT_TRUE(f.truth.tool_masks_left.empty());
  EXPECT_TRUE(f.truth.p_tip_cam.empty());
  EXPECT_EQ(cv::norm(f.left, loadFrame(full, full.frames[3]).left, cv::NORM_INF), 0.0);

  PipelineOptions replay;
  replay.tracking = false;
  replay.duration_s = 1.6;
  replay.delay_s = 1.0;
  replay.warmup_s = 0.0;
  replay.dataset = *dir_ / "peg";
  const PipelineResult with_truth = runLockstep(replay);
  replay.dataset = out;
  const PipelineResult without = runLockstep(replay);
  ASSERT_EQ(without.frames.size(), with_truth.frames.size());
  EXPECT_FALSE(without.summary.prediction_iou.all.has_value());
  EXPECT_FALSE(without.summary.kinematics_only_tip_error.all.has_value());
  ASSERT_TRUE(without.summary.opacity.all.has_value());
  EXPECT_EQ(without.summary.opacity.all->mean, with_truth.summary.opacity.all->mean);
  EXPECT_EQ(without.run.scenario, kRecordedScenario);

  // Only a "recorded" dataset may leave the truth out, on reading and on writing.
  const fs::path wrong = copy(*dir_ / "peg_without_truth");
  nlohmann::json index = nlohmann::json::parse(testing::readText(wrong / "index.json"));
  index.erase("ground_truth");
  testing::writeText(wrong / "index.json", index.dump(2));
  const std::string message = testing::errorOf([&] { (void)readDataset(wrong); });
  EXPECT_NE(message.find("index.json: ground_truth"), std::string::npos) << message;
  EXPECT_NE(message.find("\"peg-transfer\""), std::string::npos) << message;
  DatasetInfo peg_info = info;
  peg_info.scenario = "peg-transfer";
  const std::string writer_message =
      testing::errorOf([&] { DatasetWriter writer(*dir_ / "never", peg_info, full.world); });
  EXPECT_NE(writer_message.find("only a \"recorded\" dataset"), std::string::npos)
      << writer_message;
  EXPECT_FALSE(fs::exists(*dir_ / "never.partial"));
}

TEST_F(RecordedDataset, DamagedDatasetsNameTheFile) {
  const fs::path root = testing::testDirectory();
  using testing::expectFileError;
  using testing::readText;
  using testing::replaced;
  using testing::writeText;

  const fs::path no_index = copy(root / "no_index");
  fs::remove(no_index / "index.json");
  expectFileError([&] { (void)readDataset(no_index); }, no_index / "index.json", "",
                  "not a sarpd dataset");

  const fs::path version = copy(root / "version");
  writeText(version / "index.json",
            replaced(readText(version / "index.json"), "\"version\": 1", "\"version\": 7"));
  expectFileError([&] { (void)readDataset(version); }, version / "index.json", "version",
                  "version 7 is not supported");

  const fs::path outside = copy(root / "outside");
  writeText(outside / "index.json",
            replaced(readText(outside / "index.json"), "\"robot.json\"", "\"../peg/robot.json\""));
  expectFileError([&] { (void)readDataset(outside); }, outside / "index.json", "robot",
                  "names a file outside the folder");

  const fs::path missing = copy(root / "missing_frame");
  fs::remove(missing / "frames" / "000010_left.png");
  expectFileError([&] { (void)readDataset(missing); }, missing / "frames" / "000010_left.png", "",
                  "missing");

  const fs::path counts = copy(root / "counts");
  writeText(counts / "index.json", replaced(readText(counts / "index.json"), "\"frame_count\": 49",
                                            "\"frame_count\": 50"));
  expectFileError([&] { (void)readDataset(counts); }, counts / "index.json", "frame_count",
                  "robot.json has 49 frames");

  // NaN is written as null by JSON writers; 1e999 overflows a double.
  const fs::path non_finite = copy(root / "non_finite");
  const std::string index_text = readText(non_finite / "index.json");
  writeText(non_finite / "index.json",
            replaced(index_text, "\"jaw0\": ", "\"jaw0\": null, \"x\": "));
  expectFileError([&] { (void)readDataset(non_finite); }, non_finite / "index.json",
                  "tools[0].jaw0", "expected a number, got null");
  writeText(non_finite / "index.json",
            replaced(index_text, "\"jaw0\": ", "\"jaw0\": 1e999, \"x\": "));
  expectFileError([&] { (void)readDataset(non_finite); }, non_finite / "index.json", "",
                  "number overflow");

  // An image that is there but not an image: found when its frame is loaded.
  const fs::path unreadable = copy(root / "unreadable");
  writeText(unreadable / "frames" / "000003_right.png", "not a png");
  const Dataset ds = readDataset(unreadable);
  expectFileError([&] { (void)loadFrame(ds, ds.frames[3]); },
                  unreadable / "frames" / "000003_right.png", "", "not a readable image");
  fs::remove_all(root);  // eight copies of the recording
}

TEST(DatasetWriter, RefusesAFolderInUseAndLeavesNothingWhenNotFinished) {
  const fs::path root = testing::testDirectory();
  fs::create_directories(root / "used");
  testing::writeText(root / "used" / "file", "x");
  RecordOptions o = shortRecording();
  o.duration_s = 0.1;
  const std::string message = testing::errorOf([&] { (void)recordDataset(o, root / "used"); });
  EXPECT_NE(message.find("not an empty folder"), std::string::npos) << message;
  {
    WorldSetup world;
    world.arms.resize(1);
    world.rig = camera::readOpenCvStereoCalibration(kCalibration, 1e-3);
    world.rig_calibrated = world.rig;
    DatasetWriter writer(root / "unfinished", DatasetInfo{}, world);
    EXPECT_TRUE(fs::is_directory(root / "unfinished.partial"));
  }
  EXPECT_FALSE(fs::exists(root / "unfinished.partial"));
  EXPECT_FALSE(fs::exists(root / "unfinished"));
  DatasetWriterOptions bad;
  bad.image_format = "bmp";
  EXPECT_NE(testing::errorOf([&] { bad.validate(); }).find("DatasetWriterOptions.image_format"),
            std::string::npos);
}

}  // namespace
}  // namespace sarpd::sim
