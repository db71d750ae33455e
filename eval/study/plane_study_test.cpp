#include "eval/study/plane_study.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>

#include "eval/study/plane_study_spec.h"
#include "sim/scene/scene.h"
#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

constexpr double kSpeedMps = 40.0;  // 89.5 mph, inside the plane estimate's 60-105 mph

// A ball on a straight line at constant velocity (0, -v cos a, -v sin a) at
// lateral position x_m: parallel to the plane x = 0, at distance |x_m| from it.
StudyPitch StraightPitch(double x_m, int index = 0) {
  StudyPitch p;
  p.index = index;
  p.pitch_type = "FF";
  const double release_t = 0.3;
  const Eigen::Vector3d start(x_m, 16.8, 1.8);
  const Eigen::Vector3d velocity = kSpeedMps * Eigen::Vector3d(0, -16.4, -1.0).normalized();
  p.ball_at = [=](double t) { return Eigen::Vector3d(start + (t - release_t) * velocity); };
  p.release_time_s = release_t;
  p.end_time_s = release_t + (16.8 - 0.4318) / -velocity.y();
  p.release_speed_mps = kSpeedMps;
  p.release_m = start;
  p.plate_x_m = x_m;
  p.left_handed = x_m > 0;
  return p;
}

PlaneStudyOptions OneConfig(double distance_m, double height_m, double fps) {
  PlaneStudyOptions o;
  o.pixel_noise_px = 0;
  PlaneStudyConfig c;
  c.name = "perpendicular";
  c.position_m = Eigen::Vector3d(-distance_m, 8.6, height_m);
  c.look_at_m = Eigen::Vector3d(0, 8.6, 1.2);
  c.hfov_deg = 0;  // auto
  c.fps = fps;
  c.shutter_s = 0.002;
  o.configs = {c};
  return o;
}

TEST(PlaneStudy, StraightBallInThePlaneHasZeroPlaneAndMultiBlockError) {
  const PlaneStudyResult r = RunPlaneStudy({StraightPitch(0.0)}, OneConfig(40, 10, 60));
  ASSERT_EQ(r.records.size(), 2u);
  for (const PlaneStudyRecord& rec : r.records) {
    EXPECT_GT(rec.observations, 10);
    EXPECT_NEAR(rec.plane_error_mph, 0.0, 1e-6) << rec.plane_reason;
    EXPECT_NEAR(rec.multi_error_mph, 0.0, 1e-3) << rec.multi_reason;
  }
}

// A ball at x = -delta (delta toward the third-base camera at x = -D): each
// ray meets the plane x = 0 at D / (D - delta) of the way to the ball from
// the camera, so the plane's speed is v D / (D - delta); seen from x = +D it
// is v D / (D + delta).
TEST(PlaneStudy, BallParallelToThePlaneGivesTheAnalyticScaleWithOppositeSigns) {
  const double d = 30.0;
  const double delta = 0.6;
  const PlaneStudyResult r = RunPlaneStudy({StraightPitch(-delta)}, OneConfig(d, 6, 30));
  ASSERT_EQ(r.records.size(), 2u);
  const double third = MpsToMph(kSpeedMps * d / (d - delta));
  const double first = MpsToMph(kSpeedMps * d / (d + delta));
  EXPECT_NEAR(r.records[0].plane_mph, third, 1e-6);
  EXPECT_NEAR(r.records[1].plane_mph, first, 1e-6);
  EXPECT_GT(r.records[0].plane_error_mph, 1.0);
  EXPECT_LT(r.records[1].plane_error_mph, -1.0);
  EXPECT_EQ(r.configs[0].sides[0].side_name, "third_base");
  EXPECT_EQ(r.configs[0].sides[1].side_name, "first_base");
  // Both cameras together see where the ball really is.
  EXPECT_NEAR(r.records[0].multi_error_mph, 0.0, 1e-3);
}

TEST(PlaneStudy, CorrectiveShiftOfABallParallelToThePlaneIsItsOffset) {
  for (double x : {-0.6, 0.45}) {
    const PlaneStudyResult r =
        RunPlaneStudy({StraightPitch(x, 0), StraightPitch(x, 1)}, OneConfig(42, 20, 30));
    for (int side = 0; side < 2; ++side) {
      const PlaneStudySide& s = r.configs[0].sides[side];
      EXPECT_NEAR(s.shift_m, x, 1e-4) << s.side_name << " " << s.shift_reason;
      EXPECT_NEAR(s.mean_error_at_shift_mph, 0.0, 1e-3);
    }
  }
}

TEST(PlaneStudy, PerHandShiftsAreEachHandsOffset) {
  // A right-hander's ball at x = -0.6, a left-hander's at +0.45.
  const PlaneStudyResult r =
      RunPlaneStudy({StraightPitch(-0.6, 0), StraightPitch(0.45, 1)}, OneConfig(35, 15, 60));
  for (int side = 0; side < 2; ++side) {
    const PlaneStudySide& s = r.configs[0].sides[side];
    EXPECT_NEAR(s.shift_rhp_m, -0.6, 1e-4);
    EXPECT_NEAR(s.shift_lhp_m, 0.45, 1e-4);
    // Both together: between the two.
    EXPECT_GT(s.shift_m, -0.6);
    EXPECT_LT(s.shift_m, 0.45);
  }
}

TEST(PlaneStudy, FindPlaneShiftBisectsAndRefusesNoSignChange) {
  EXPECT_NEAR(FindPlaneShift([](double o) { return 2.0 * (o - 0.3); }, -5, 5, 1e-9), 0.3, 1e-8);
  EXPECT_NEAR(FindPlaneShift([](double o) { return std::tanh(0.7 - o); }, -5, 5, 1e-9), 0.7, 1e-8);
  EXPECT_TRUE(std::isnan(FindPlaneShift([](double o) { return o * o + 1; }, -5, 5, 1e-6)));
}

TEST(PlaneStudy, ErrorStatsAreMeanSampleSdAndMae) {
  const ErrorStats s = ComputeErrorStats({1.0, -3.0, std::nan(""), 2.0});
  EXPECT_EQ(s.n, 3);
  EXPECT_DOUBLE_EQ(s.mean, 0.0);
  EXPECT_DOUBLE_EQ(s.sd, std::sqrt((1.0 + 9.0 + 4.0) / 2.0));
  EXPECT_DOUBLE_EQ(s.mae, 2.0);
}

TEST(PlaneStudy, NoiseHasTheGivenSigmaAndPointsOutsideTheImageAreDropped) {
  PlaneStudyConfig c = OneConfig(40, 10, 1000).configs[0];
  c.shutter_s = 0.0005;
  const Camera cam = StudyCamera(c, 0);
  const StudyPitch p = StraightPitch(0.0);
  const std::vector<TimedPixel> exact = ObservePitch(p, cam, 0.0, 7);
  const std::vector<TimedPixel> noisy = ObservePitch(p, cam, 0.5, 7);
  ASSERT_EQ(exact.size(), noisy.size());
  ASSERT_GT(exact.size(), 300u);
  double ss = 0;
  for (size_t i = 0; i < exact.size(); ++i) ss += (noisy[i].pixel - exact[i].pixel).squaredNorm();
  EXPECT_NEAR(std::sqrt(ss / (2 * exact.size())), 0.5, 0.05);
  // Every frame from the release to the plate, at mid-exposure.
  EXPECT_GE(exact.front().time_s, p.release_time_s);
  EXPECT_LE(exact.back().time_s, p.end_time_s);
  // Looking away from the field: nothing in the image.
  c.look_at_m = Eigen::Vector3d(-80, 8.6, 10);
  c.hfov_deg = 20;
  EXPECT_TRUE(ObservePitch(p, StudyCamera(c, 0), 0.0, 7).empty());
}

TEST(PlaneStudy, AutoHfovShowsTheWholePitchOfEitherHand) {
  const PlaneStudyConfig c = OneConfig(20, 3, 30).configs[0];
  for (int side = 0; side < 2; ++side) {
    const Camera cam = StudyCamera(c, side);
    for (double x : {-0.7, 0.7}) {
      for (const Eigen::Vector3d& q :
           {Eigen::Vector3d(x, 17.0, 2.0), Eigen::Vector3d(0, 0.43, 0.4)}) {
        const auto px = cam.ProjectToPixel(q);
        ASSERT_TRUE(px);
        EXPECT_TRUE(cam.InImage(*px)) << side << " " << q.transpose();
      }
    }
  }
}

std::vector<StudyPitch> SampledPitches(int n) {
  const std::string name = "<embedded default.json>";
  return SampleStudyPitches(ParseJsonText(EmbeddedDefaultSceneText(), name), name, n, 5);
}

TEST(PlaneStudy, SampledPlaysGiveIdenticalResultsWithOneAndTwoThreadsAndHaveBothHands) {
  PlaneStudyOptions o =
      ParsePlaneStudySpec(ParseJsonText(DefaultPlaneStudySpecText(), "default"), "default");
  o.configs.resize(2);
  PlaneStudyResult one, two;
  std::vector<StudyPitch> p1, p2;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    p1 = SampledPitches(12);
    one = RunPlaneStudy(p1, o);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    p2 = SampledPitches(12);
    two = RunPlaneStudy(p2, o);
  }
  int left = 0, right = 0;
  for (size_t i = 0; i < p1.size(); ++i) {
    EXPECT_EQ(p1[i].release_m, p2[i].release_m);
    (p1[i].left_handed ? left : right) += 1;
    // A left-hander releases on the first-base side, a right-hander on the third.
    EXPECT_EQ(p1[i].left_handed, p1[i].release_m.x() > 0) << i;
  }
  EXPECT_GT(left, 0);
  EXPECT_GT(right, 0);
  ASSERT_EQ(one.records.size(), two.records.size());
  auto same = [](double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; };
  for (size_t i = 0; i < one.records.size(); ++i) {
    EXPECT_TRUE(same(one.records[i].plane_error_mph, two.records[i].plane_error_mph)) << i;
    EXPECT_TRUE(same(one.records[i].multi_error_mph, two.records[i].multi_error_mph)) << i;
  }
  for (size_t c = 0; c < one.configs.size(); ++c) {
    for (int s = 0; s < 2; ++s) {
      EXPECT_TRUE(same(one.configs[c].sides[s].shift_m, two.configs[c].sides[s].shift_m));
    }
  }
}

// Oracle: the ball slows down in flight, so |v| at 50 ft (PITCHf/x's
// start_speed, the ball's own velocity from the flight) lies below the
// release speed; held against it, every estimate's error grows by exactly
// that difference (the estimates themselves do not change).
TEST(PlaneStudy, AStartSpeedTruthShiftsEveryErrorByTheDrop) {
  PlaneStudyOptions o =
      ParsePlaneStudySpec(ParseJsonText(DefaultPlaneStudySpecText(), "default"), "default");
  o.configs.resize(1);
  const std::vector<StudyPitch> p = SampledPitches(6);
  const PlaneStudyResult at_release = RunPlaneStudy(p, o);
  o.truth_speed = "start_50ft";
  const PlaneStudyResult at_50ft = RunPlaneStudy(p, o);
  ASSERT_EQ(at_release.records.size(), at_50ft.records.size());
  for (size_t i = 0; i < at_release.records.size(); ++i) {
    const StudyPitch& pitch = p[at_release.records[i].play];
    const double drop_mph = MpsToMph(pitch.release_speed_mps - pitch.start_speed_50ft_mps);
    EXPECT_GT(drop_mph, 0.1) << i;
    EXPECT_NEAR(at_50ft.records[i].truth_mph, MpsToMph(pitch.start_speed_50ft_mps), 1e-9);
    EXPECT_NEAR(at_50ft.records[i].plane_error_mph - at_release.records[i].plane_error_mph,
                drop_mph, 1e-9)
        << i;
    EXPECT_NEAR(at_50ft.records[i].multi_error_mph - at_release.records[i].multi_error_mph,
                drop_mph, 1e-9)
        << i;
  }
}

TEST(PlaneStudy, PitcherHandOverridesTheFamilysHand) {
  const std::string name = "<embedded default.json>";
  const nlohmann::json family = ParseJsonText(EmbeddedDefaultSceneText(), name);
  for (const char* hand : {"right", "left"}) {
    const std::vector<StudyPitch> p =
        SampleStudyPitches(WithPitcherHand(family, hand, name), name, 8, 3);
    for (const StudyPitch& q : p) {
      EXPECT_EQ(q.left_handed, std::string(hand) == "left");
      EXPECT_EQ(q.release_m.x() > 0, q.left_handed);
    }
  }
  EXPECT_THROW(WithPitcherHand(nlohmann::json::object(), "right", "x.json"), InputError);
}

TEST(PlaneStudySpec, TheDefaultSpecParsesWithBothSidesAndASweep) {
  const PlaneStudyOptions o =
      ParsePlaneStudySpec(ParseJsonText(DefaultPlaneStudySpecText(), "default"), "default");
  ASSERT_GE(o.configs.size(), 3u);
  EXPECT_EQ(o.configs[0].position_m, Eigen::Vector3d(-42, 12, 26));  // the high_side preset
  EXPECT_EQ(o.configs[0].fps, 30);
}

void ExpectSpecError(const std::string& text, const std::vector<std::string>& parts) {
  try {
    ParsePlaneStudySpec(ParseJsonText(text, "bad_spec.json"), "bad_spec.json");
    ADD_FAILURE() << "no error for " << text;
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad_spec.json"), std::string::npos) << m;
    for (const std::string& p : parts) EXPECT_NE(m.find(p), std::string::npos) << p << " in " << m;
  }
}

TEST(PlaneStudySpec, BadInputNamesTheFileTheFieldAndWhatWasExpected) {
  const std::string head = R"({"format": "legotracker.plane_study_spec/1", )";
  const std::string cam = R"("look_at_m": [0, 9, 1], "fps": 30)";
  ExpectSpecError(head + R"("configs": [{"name": "a", "position_m": [0, 1, 2], )" + cam + "}]}",
                  {"/configs/0", "position_m", "off the plane"});
  ExpectSpecError(head + R"("configs": [{"name": "a", "position_m": [-9, 1, 2], "fps": 30}]})",
                  {"/configs/0", "look_at_m"});
  ExpectSpecError(head + R"("plays_": 3, "configs": []})", {"plays_", "did you mean"});
  ExpectSpecError(head + R"("plays": -3})", {"/plays", "> 0"});
  ExpectSpecError(head + R"("sweep": {"distances_m": [20, "x"], "heights_m": [3], "fps": [30]}})",
                  {"/sweep/distances_m/1", "finite number"});
  ExpectSpecError(head + R"("plane_speed": {"plane_rotation_deg": 95}, "configs": [{"name": "a",
                  "position_m": [-9, 1, 2], )" +
                      cam + "}]}",
                  {"/plane_speed", "plane_rotation_deg"});
  ExpectSpecError(head + R"("shift_search_m": [1, 2], "configs": []})",
                  {"shift_search_m", "min < 0"});
  ExpectSpecError(R"({"format": "legotracker.scene/1"})", {"format"});
  ExpectSpecError(head + R"("plays": 3})", {"configs", "at least one"});
  ExpectSpecError(head + R"("pitcher_hand": "both", "plays": 3})", {"pitcher_hand", "\"right\""});
  ExpectSpecError(head + R"("truth_speed": "statcast", "plays": 3})",
                  {"truth_speed", "start_50ft"});
}

}  // namespace
}  // namespace lego
