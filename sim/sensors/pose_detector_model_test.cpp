#include "sim/sensors/pose_detector_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"

namespace lego {
namespace {

constexpr int kWidth = 1280, kHeight = 720;
constexpr double kFps = 30, kShutterS = 1.0 / 60;

Camera TestCamera() {
  Camera cam;
  cam.name = "test";
  cam.width = kWidth;
  cam.height = kHeight;
  cam.fx = cam.fy = 1000;
  cam.cx = kWidth / 2.0;
  cam.cy = kHeight / 2.0;
  cam.fps = kFps;
  cam.shutter_s = kShutterS;
  return cam;
}

// A standing figure 180 px tall whose top-left joint region starts at
// (x0, y0): joints spread over a 60 × 180 px box, distinct per joint.
PersonFrameTruth StandingPerson(const std::string& role, double x0, double y0) {
  PersonFrameTruth p;
  p.role = role;
  double l = 1e9, t = 1e9, r = -1e9, b = -1e9;
  for (int j = 0; j < kNumCocoJoints; ++j) {
    const double x = x0 + 60.0 * (j % 4) / 3.0;
    const double y = y0 + 180.0 * (j / 4) / 4.0;
    p.joints_px[j] = {x, y};
    p.joints_m[j] = {x / 100, y / 100, 10};
    p.in_image[j] = true;
    l = std::min(l, x);
    r = std::max(r, x);
    t = std::min(t, y);
    b = std::max(b, y);
  }
  p.box_px = {l, t, r, b};
  return p;
}

// Moves every joint and the box by d.
PersonFrameTruth Shifted(PersonFrameTruth p, const Eigen::Vector2d& d) {
  for (auto& px : p.joints_px) px += d;
  p.box_px = {p.box_px[0] + d.x(), p.box_px[1] + d.y(), p.box_px[2] + d.x(), p.box_px[3] + d.y()};
  return p;
}

// A block of `frames` frames in which each person of `people` moves by its
// velocity (px per frame) from its frame-0 pose.
BlockTruth MovingBlock(const std::vector<PersonFrameTruth>& people,
                       const std::vector<Eigen::Vector2d>& velocity_px_per_frame, int frames,
                       const std::string& name = "home") {
  BlockTruth block;
  block.name = name;
  block.frame_count = frames;
  for (int i = 0; i < frames; ++i) {
    FrameTruth f;
    for (size_t k = 0; k < people.size(); ++k) {
      f.people.push_back(Shifted(people[k], velocity_px_per_frame[k] * i));
    }
    block.frames.push_back(f);
  }
  return block;
}

BlockTruth StaticBlock(const std::vector<PersonFrameTruth>& people, int frames,
                       const std::string& name = "home") {
  return MovingBlock(people, std::vector<Eigen::Vector2d>(people.size(), Eigen::Vector2d::Zero()),
                     frames, name);
}

// Options with every error source off except those a test turns on.
PoseDetectorOptions Quiet() {
  PoseDetectorOptions o = PoseDetectorOptions::Perfect();
  o.confidence_sharp = 0.85;
  return o;
}

// |measured - p| within 4 binomial standard deviations of n trials.
void ExpectBinomial(int hits, int n, double p, const std::string& what) {
  const double rate = static_cast<double>(hits) / n;
  const double bound = 4 * std::sqrt(p * (1 - p) / n) + 1e-12;
  EXPECT_NEAR(rate, p, bound) << what << ": " << hits << " of " << n;
}

bool SamePose(const PersonPose& a, const PersonPose& b) {
  for (int j = 0; j < kNumCocoJoints; ++j) {
    if (a.joints[j].confidence != b.joints[j].confidence) return false;
    if (a.joints[j].Found() && a.joints[j].px != b.joints[j].px) return false;
  }
  return true;
}

bool SameFrame(const PoseFrame& a, const PoseFrame& b) {
  if (a.frame != b.frame || a.people.size() != b.people.size()) return false;
  for (size_t k = 0; k < a.people.size(); ++k) {
    if (!SamePose(a.people[k], b.people[k])) return false;
  }
  return true;
}

TEST(PoseDetectorModel, PerJointMissRateMatchesConfiguredRate) {
  const int n = 4000;
  const BlockTruth block = StaticBlock({StandingPerson("batter", 600, 300)}, n);
  PoseDetectorOptions o;  // the paper-like defaults
  o.spectator_count = 0;
  o.merge_probability = 0;
  o.min_joints_per_person = 1;  // a person with any joint found is listed
  const auto frames = SimulatePoseDetector(block, TestCamera(), o, 42);
  ASSERT_EQ(frames.size(), static_cast<size_t>(n));
  std::array<int, kNumCocoJoints> missed{};
  for (const PoseFrame& f : frames) {
    ASSERT_LE(f.people.size(), 1u);
    for (int j = 0; j < kNumCocoJoints; ++j) {
      missed[j] += (f.people.empty() || !f.people[0].joints[j].Found()) ? 1 : 0;
    }
  }
  for (int j = 0; j < kNumCocoJoints; ++j) {
    ExpectBinomial(missed[j], n, kDefaultJointMissProbability[j], std::string(kCocoJointNames[j]));
  }
  // The defaults follow the paper: wrists miss most among the body joints.
  EXPECT_NEAR(kDefaultJointMissProbability[CocoIndex(CocoJoint::kRightWrist)], 0.28, 0.05);
  EXPECT_NEAR(kDefaultJointMissProbability[CocoIndex(CocoJoint::kLeftElbow)], 0.10, 0.03);
}

// Sample variance of n draws with true variance s2: (n-1) S²/s2 ~ χ²(n-1),
// whose standard deviation is sqrt(2(n-1)); 4 of them bound S²/s2 - 1.
void ExpectVariance(const std::vector<double>& residuals, double sigma, const std::string& what) {
  const double n = residuals.size();
  double mean = 0;
  for (double r : residuals) mean += r / n;
  double ss = 0;
  for (double r : residuals) ss += (r - mean) * (r - mean);
  const double ratio = ss / (n - 1) / (sigma * sigma);
  EXPECT_NEAR(ratio, 1.0, 4 * std::sqrt(2 / (n - 1))) << what;
  EXPECT_NEAR(mean, 0.0, 4 * sigma / std::sqrt(n)) << what;
}

TEST(PoseDetectorModel, NoiseStandardDeviationMatchesSigmaAndGrowsWithBlur) {
  // Three-frame blocks read in the middle frame, one seed per trial. Person 0
  // is still, person 1 moves 40 px per frame: blur = 40 × fps × shutter =
  // 20 px, so its sigma is hypot(2.5, 0.2 × 20) = 4.717 px.
  const BlockTruth block =
      MovingBlock({StandingPerson("pitcher", 100, 300), StandingPerson("batter", 600, 100)},
                  {{0, 0}, {40, 0}}, 3);
  PoseDetectorOptions o = Quiet();
  o.noise_sigma_px = 2.5;
  o.blur_noise_fraction = 0.2;
  std::vector<double> still, moving;
  for (int s = 0; s < 1000; ++s) {
    const PoseFrame f = SimulatePoseFrame(block, 1, TestCamera(), o, 500 + s);
    ASSERT_EQ(f.people.size(), 2u);
    for (int k = 0; k < 2; ++k) {
      const PersonFrameTruth& t = block.frames[1].people[k];
      for (int j = 0; j < kNumCocoJoints; ++j) {
        ASSERT_TRUE(f.people[k].joints[j].Found());
        const Eigen::Vector2d r = f.people[k].joints[j].px - t.joints_px[j];
        (k == 0 ? still : moving).push_back(r.x());
        (k == 0 ? still : moving).push_back(r.y());
      }
    }
  }
  ExpectVariance(still, 2.5, "still");
  ExpectVariance(moving, std::hypot(2.5, 0.2 * 20), "moving");
}

TEST(PoseDetectorModel, BlurRaisesMissesAsTheFormulaSays) {
  // Three-frame blocks, read in the middle frame: a person moving v px per
  // frame smears each joint over v × fps × shutter = v / 2 px.
  PoseDetectorOptions o = Quiet();
  o.miss_probability.fill(0.1);
  o.blur_scale_px = 12;
  const int n = 3000;
  for (double v : {0.0, 12.0, 24.0, 48.0}) {
    const BlockTruth block = MovingBlock({StandingPerson("pitcher", 300, 300)}, {{v, 0}}, 3);
    const double blur = v * kFps * kShutterS;
    const double expected = 1 - (1 - 0.1) * std::exp(-blur / 12);
    int missed = 0, trials = 0;
    for (int s = 0; s < n; ++s) {
      const PoseFrame f = SimulatePoseFrame(block, 1, TestCamera(), o, 1000 + s);
      for (int j = 0; j < kNumCocoJoints; ++j) {
        ++trials;
        missed += (f.people.empty() || !f.people[0].joints[j].Found()) ? 1 : 0;
      }
    }
    ExpectBinomial(missed, trials, expected, "v = " + std::to_string(v));
  }
}

TEST(PoseDetectorModel, ConfidenceFallsWithBlur) {
  // Mean confidence = confidence_sharp · exp(-blur / scale) when neither
  // clamp is reached (sigma 0.02 keeps it > 10 sigma inside).
  PoseDetectorOptions o = Quiet();
  o.confidence_sharp = 0.8;
  o.confidence_sigma = 0.02;
  o.confidence_blur_scale_px = 20;
  for (double v : {0.0, 20.0, 40.0}) {
    const BlockTruth block = MovingBlock({StandingPerson("pitcher", 300, 300)}, {{0, v}}, 3);
    const double expected = 0.8 * std::exp(-(v / 2) / 20);
    double sum = 0;
    int count = 0;
    for (int s = 0; s < 200; ++s) {
      const PoseFrame f = SimulatePoseFrame(block, 1, TestCamera(), o, s);
      for (const auto& k : f.people.at(0).joints) {
        sum += k.confidence;
        ++count;
      }
    }
    EXPECT_NEAR(sum / count, expected, 4 * 0.02 / std::sqrt(count)) << "v = " << v;
  }
}

TEST(PoseDetectorModel, OccludedJointsMissAtTheirRateAndOutOfImageJointsAlways) {
  PersonFrameTruth p = StandingPerson("catcher", 300, 300);
  const int kOccluded = CocoIndex(CocoJoint::kLeftWrist);
  const int kOutside = CocoIndex(CocoJoint::kRightAnkle);
  const int kBehind = CocoIndex(CocoJoint::kLeftAnkle);
  p.occluded[kOccluded] = true;
  p.joints_px[kOutside] = {-40, 500};
  p.in_image[kOutside] = false;
  p.joints_px[kBehind] = {std::nan(""), std::nan("")};
  p.in_image[kBehind] = false;
  // A flag wins over a plausible pixel: in_image false is never found.
  const int kFlagged = CocoIndex(CocoJoint::kNeck);
  p.in_image[kFlagged] = false;
  const int n = 4000;
  const BlockTruth block = StaticBlock({p}, n);
  PoseDetectorOptions o = Quiet();
  o.miss_probability.fill(0.05);
  o.occluded_miss_probability = 0.7;
  const auto frames = SimulatePoseDetector(block, TestCamera(), o, 99);
  int occluded_missed = 0, other_missed = 0, others = 0;
  for (const PoseFrame& f : frames) {
    ASSERT_EQ(f.people.size(), 1u);
    const PersonPose& q = f.people[0];
    EXPECT_FALSE(q.joints[kOutside].Found());
    EXPECT_FALSE(q.joints[kBehind].Found());
    EXPECT_FALSE(q.joints[kFlagged].Found());
    occluded_missed += q.joints[kOccluded].Found() ? 0 : 1;
    for (int j = 0; j < kNumCocoJoints; ++j) {
      if (j == kOccluded || j == kOutside || j == kBehind || j == kFlagged) continue;
      ++others;
      other_missed += q.joints[j].Found() ? 0 : 1;
    }
  }
  ExpectBinomial(occluded_missed, n, 0.7, "occluded");
  ExpectBinomial(other_missed, others, 0.05, "visible");
}

// Two people of identical 60 × 180 boxes, the second shifted right by `dx`
// px (IoU = (60 - dx) / (60 + dx)), and a third far away.
BlockTruth OverlapBlock(double dx, int frames) {
  return StaticBlock({StandingPerson("batter", 500, 300), StandingPerson("umpire", 500 + dx, 300),
                      StandingPerson("pitcher", 1000, 100)},
                     frames);
}

TEST(PoseDetectorModel, OverlappingPeopleMergeAtTheConfiguredRate) {
  const int n = 4000;
  const BlockTruth block = OverlapBlock(12, n);  // IoU = 48 / 72 = 0.667
  PoseDetectorOptions o = Quiet();
  o.merge_iou_threshold = 0.3;
  o.merge_probability = 0.25;
  const auto frames = SimulatePoseDetector(block, TestCamera(), o, 5);
  const auto& a = block.frames[0].people[0];
  const auto& b = block.frames[0].people[1];
  const auto& far = block.frames[0].people[2];
  int merges = 0, from_a = 0, merged_joints = 0;
  for (const PoseFrame& f : frames) {
    ASSERT_TRUE(f.people.size() == 2 || f.people.size() == 3);
    // The far person always comes out whole and exact.
    bool far_seen = false;
    for (const auto& q : f.people) {
      far_seen = far_seen || q.joints[0].px == far.joints_px[0];
    }
    EXPECT_TRUE(far_seen);
    if (f.people.size() == 2) {
      ++merges;
      const PersonPose& m = f.people[0];  // truth order: the merged pair first
      for (int j = 0; j < kNumCocoJoints; ++j) {
        ASSERT_TRUE(m.joints[j].Found());
        const bool is_a = m.joints[j].px == a.joints_px[j];
        const bool is_b = m.joints[j].px == b.joints_px[j];
        EXPECT_TRUE(is_a || is_b) << "joint " << j;
        from_a += is_a ? 1 : 0;
        ++merged_joints;
      }
    }
  }
  ExpectBinomial(merges, n, 0.25, "merges");
  ExpectBinomial(from_a, merged_joints, 0.5, "joints from the first person");

  // Below the IoU threshold nobody merges.
  const BlockTruth apart = OverlapBlock(40, 500);  // IoU = 20 / 100 = 0.2
  for (const PoseFrame& f : SimulatePoseDetector(apart, TestCamera(), o, 5)) {
    EXPECT_EQ(f.people.size(), 3u);
  }
}

TEST(PoseDetectorModel, PeopleComeInRandomOrder) {
  // Three still people, no other error: the first person's place in the
  // list is uniform over the three places.
  const int n = 3000;
  const BlockTruth block =
      StaticBlock({StandingPerson("pitcher", 100, 100), StandingPerson("batter", 500, 300),
                   StandingPerson("catcher", 900, 300)},
                  n);
  PoseDetectorOptions o = Quiet();
  o.shuffle_people = true;
  const Eigen::Vector2d nose = block.frames[0].people[0].joints_px[0];
  std::array<int, 3> place{};
  for (const PoseFrame& f : SimulatePoseDetector(block, TestCamera(), o, 11)) {
    ASSERT_EQ(f.people.size(), 3u);
    for (int k = 0; k < 3; ++k) place[k] += f.people[k].joints[0].px == nose ? 1 : 0;
  }
  EXPECT_EQ(place[0] + place[1] + place[2], n);
  for (int k = 0; k < 3; ++k) ExpectBinomial(place[k], n, 1.0 / 3, "place " + std::to_string(k));
}

TEST(PoseDetectorModel, SpectatorsAppearInTheStandsBandAtTheConfiguredRate) {
  const int n = 2000;
  BlockTruth block = StaticBlock({}, n);
  PoseDetectorOptions o = Quiet();
  o.spectator_count = 5;
  o.spectator_presence = 0.3;
  o.spectator_band_top = 0.05;
  o.spectator_band_bottom = 0.25;
  o.spectator_min_height = 0.04;
  o.spectator_max_height = 0.08;
  o.spectator_joint_miss_probability = 0;
  const auto frames = SimulatePoseDetector(block, TestCamera(), o, 3);
  int extras = 0;
  for (const PoseFrame& f : frames) {
    extras += static_cast<int>(f.people.size());
    for (const PersonPose& q : f.people) {
      double top = 1e9, bottom = -1e9;
      for (const auto& k : q.joints) {
        if (!k.Found()) continue;
        top = std::min(top, k.px.y());
        bottom = std::max(bottom, k.px.y());
      }
      // Box height at most max_height; centre in the band (to half a px).
      EXPECT_LE(bottom - top, 0.08 * kHeight + 1e-9);
      const double centre = 0.5 * (top + bottom);
      EXPECT_GE(centre, 0.05 * kHeight - 0.5 - 0.03 * 0.08 * kHeight);
      EXPECT_LE(centre, 0.25 * kHeight - 0.5 + 0.03 * 0.08 * kHeight);
    }
  }
  ExpectBinomial(extras, 5 * n, 0.3, "spectators present");
}

TEST(PoseDetectorModel, PerfectPresetReproducesTruth) {
  PersonFrameTruth a = StandingPerson("batter", 500, 300);
  a.occluded[3] = true;
  a.in_image[5] = false;
  a.joints_px[5] = {-20, 300};
  PersonFrameTruth b = StandingPerson("umpire", 510, 300);  // IoU 0.71: no merge in perfect
  PersonFrameTruth gone = StandingPerson("pitcher", 2000, 300);
  for (bool& in : gone.in_image) in = false;
  const BlockTruth block = MovingBlock({a, b, gone}, {{60, 0}, {0, 0}, {0, 0}}, 6);
  const auto frames = SimulatePoseDetector(block, TestCamera(), PoseDetectorOptions::Perfect(), 1);
  ASSERT_EQ(frames.size(), 6u);
  for (int i = 0; i < 6; ++i) {
    const PoseFrame& f = frames[i];
    EXPECT_EQ(f.frame, i);
    ASSERT_EQ(f.people.size(), 2u);  // the person with no joint in the image is left out
    for (int k = 0; k < 2; ++k) {
      const PersonFrameTruth& t = block.frames[i].people[k];
      for (int j = 0; j < kNumCocoJoints; ++j) {
        const Keypoint2d& q = f.people[k].joints[j];
        EXPECT_EQ(q.Found(), t.in_image[j]);
        if (t.in_image[j]) {
          EXPECT_EQ(q.px, t.joints_px[j]);
          EXPECT_EQ(q.confidence, 1.0);
        }
      }
    }
  }
  // The JSON preset is the same setting.
  const nlohmann::json doc = {{"preset", "perfect"}};
  const auto from_json = SimulatePoseDetector(
      block, TestCamera(), PoseDetectorOptionsFromJson(JsonView(doc, "scene.json")), 1);
  for (int i = 0; i < 6; ++i) EXPECT_TRUE(SameFrame(from_json[i], frames[i]));
}

TEST(PoseDetectorModel, DeterministicWhateverTheCallOrder) {
  const int n = 40;
  const BlockTruth block =
      MovingBlock({StandingPerson("batter", 500, 300), StandingPerson("umpire", 515, 300),
                   StandingPerson("pitcher", 900, 100)},
                  {{3, 1}, {0, 0}, {-2, 4}}, n);
  const PoseDetectorOptions o;  // every error source on
  const Camera cam = TestCamera();
  const auto once = SimulatePoseDetector(block, cam, o, 2024);
  const auto twice = SimulatePoseDetector(block, cam, o, 2024);
  int differs_from_other_seed = 0;
  const auto other = SimulatePoseDetector(block, cam, o, 2025);
  for (int i = n - 1; i >= 0; --i) {
    EXPECT_TRUE(SameFrame(once[i], twice[i])) << i;
    EXPECT_TRUE(SameFrame(once[i], SimulatePoseFrame(block, i, cam, o, 2024))) << i;
    differs_from_other_seed += SameFrame(once[i], other[i]) ? 0 : 1;
  }
  EXPECT_GT(differs_from_other_seed, n / 2);
  // A frame does not depend on frames beyond its neighbours: a block cut
  // short after frame 11 gives the same frames 0..10.
  BlockTruth cut = block;
  cut.frames.resize(12);
  for (int i = 0; i <= 10; ++i)
    EXPECT_TRUE(SameFrame(once[i], SimulatePoseFrame(cut, i, cam, o, 2024)));
}

TEST(PoseDetectorModel, CheckNamesTheBrokenField) {
  auto where = [](PoseDetectorOptions o) -> std::string {
    try {
      o.Check();
    } catch (const InputError& e) {
      return e.where();
    }
    return "";
  };
  EXPECT_EQ(where(PoseDetectorOptions()), "");
  EXPECT_EQ(where(PoseDetectorOptions::Perfect()), "");
  PoseDetectorOptions o;
  o.noise_sigma_px = -1;
  EXPECT_EQ(where(o), "PoseDetectorOptions.noise_sigma_px");
  o = {};
  o.miss_probability[4] = 1.5;
  EXPECT_EQ(where(o), "PoseDetectorOptions.miss_probability.right_wrist");
  o = {};
  o.confidence_min = 0;
  EXPECT_EQ(where(o), "PoseDetectorOptions.confidence_min");
  o = {};
  o.merge_iou_threshold = 1;
  EXPECT_EQ(where(o), "PoseDetectorOptions.merge_iou_threshold");
  o = {};
  o.spectator_band_bottom = 0.5;
  o.spectator_band_top = 0.6;
  EXPECT_EQ(where(o), "PoseDetectorOptions.spectator_band_bottom");
  o = {};
  o.min_joints_per_person = 0;
  EXPECT_EQ(where(o), "PoseDetectorOptions.min_joints_per_person");
}

std::string JsonError(const nlohmann::json& doc) {
  const nlohmann::json root = {{"detectors", {{"pose", doc}}}};
  const JsonView pose = JsonView(root, "scene.json").Object("detectors").Object("pose");
  try {
    PoseDetectorOptionsFromJson(pose);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PoseDetectorModel, OptionsFromJson) {
  const nlohmann::json doc = {{"noise_sigma_px", 4.5},
                              {"blur_scale_px", 0},
                              {"miss_probability", {{"right_wrist", 0.5}, {"nose", 0.9}}},
                              {"merge_probability", 0.1},
                              {"shuffle_people", false},
                              {"spectator_count", 2},
                              {"min_joints_per_person", 5}};
  const PoseDetectorOptions o = PoseDetectorOptionsFromJson(JsonView(doc, "scene.json"));
  EXPECT_EQ(o.noise_sigma_px, 4.5);
  EXPECT_EQ(o.blur_scale_px, 0);
  EXPECT_EQ(o.miss_probability[CocoIndex(CocoJoint::kRightWrist)], 0.5);
  EXPECT_EQ(o.miss_probability[CocoIndex(CocoJoint::kNose)], 0.9);
  // Joints not named keep their defaults.
  EXPECT_EQ(o.miss_probability[CocoIndex(CocoJoint::kLeftWrist)],
            kDefaultJointMissProbability[CocoIndex(CocoJoint::kLeftWrist)]);
  EXPECT_EQ(o.merge_probability, 0.1);
  EXPECT_FALSE(o.shuffle_people);
  EXPECT_EQ(o.spectator_count, 2);
  EXPECT_EQ(o.min_joints_per_person, 5);
  EXPECT_EQ(o.confidence_sharp, PoseDetectorOptions().confidence_sharp);

  // A perfect preset with one override keeps the rest perfect.
  const nlohmann::json p = {{"preset", "perfect"}, {"noise_sigma_px", 1.0}};
  const PoseDetectorOptions q = PoseDetectorOptionsFromJson(JsonView(p, "scene.json"));
  EXPECT_EQ(q.noise_sigma_px, 1.0);
  EXPECT_EQ(q.merge_probability, 0);
  EXPECT_EQ(q.spectator_count, 0);

  EXPECT_EQ(
      JsonError({{"noise_sigma_px", -1}}).rfind("scene.json:/detectors/pose/noise_sigma_px: ", 0),
      0u);
  EXPECT_EQ(JsonError({{"miss_probability", {{"right_wrist", 2}}}})
                .rfind("scene.json:/detectors/pose/miss_probability/right_wrist: ", 0),
            0u);
  EXPECT_EQ(JsonError({{"miss_probability", {{"wrist", 0.1}}}})
                .rfind("scene.json:/detectors/pose/miss_probability/wrist: unknown joint", 0),
            0u);
  EXPECT_EQ(JsonError({{"noise_sigma", 1}})
                .rfind("scene.json:/detectors/pose/noise_sigma: unknown key", 0),
            0u);
  EXPECT_EQ(JsonError({{"spectator_count", "many"}})
                .rfind("scene.json:/detectors/pose/spectator_count: ", 0),
            0u);
  EXPECT_EQ(JsonError({{"preset", "sloppy"}}).rfind("scene.json:/detectors/pose/preset: ", 0), 0u);
  EXPECT_EQ(JsonError({{"spectator_band_top", 0.5}, {"spectator_band_bottom", 0.4}})
                .rfind("scene.json:/detectors/pose/spectator_band_bottom: ", 0),
            0u);
  EXPECT_EQ(JsonError(nlohmann::json::object()), "");
}

}  // namespace
}  // namespace lego
