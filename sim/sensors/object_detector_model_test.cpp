#include "sim/sensors/object_detector_model.h"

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
constexpr double kFx = 1000;
constexpr double kDepthM = 10;  // every object 10 m in front of the camera: 100 px per m

// The camera at the world origin looking along +z (cam_from_world identity).
Camera TestCamera() {
  Camera cam;
  cam.name = "test";
  cam.width = kWidth;
  cam.height = kHeight;
  cam.fx = cam.fy = kFx;
  cam.cx = kWidth / 2.0;
  cam.cy = kHeight / 2.0;
  cam.fps = kFps;
  cam.shutter_s = kShutterS;
  return cam;
}

BatFrameTruth Bat(const Eigen::Vector2d& knob_px, const Eigen::Vector2d& tip_px,
                  double depth_m = kDepthM) {
  BatFrameTruth b;
  b.knob_px = knob_px;
  b.tip_px = tip_px;
  b.knob_m = {0, 0, depth_m};
  b.tip_m = {0.8, 0, depth_m};
  auto inside = [](const Eigen::Vector2d& p) {
    return p.x() >= -0.5 && p.y() >= -0.5 && p.x() < kWidth - 0.5 && p.y() < kHeight - 0.5;
  };
  b.knob_in_image = inside(knob_px);
  b.tip_in_image = inside(tip_px);
  return b;
}

// Three frames of a bat translating by v px per frame (knob and tip alike),
// and a still glove; the middle frame is read. Blur = |v| × fps × shutter.
BlockTruth BatBlock(const Eigen::Vector2d& v, const std::string& name = "home") {
  BlockTruth block;
  block.name = name;
  block.frame_count = 3;
  for (int i = 0; i < 3; ++i) {
    FrameTruth f;
    const Eigen::Vector2d shift = v * (i - 1);
    f.bat = Bat(Eigen::Vector2d(600, 300) + shift, Eigen::Vector2d(680, 260) + shift);
    GloveFrameTruth g;
    g.position_m = {0, 0, kDepthM};
    g.pixel = {300, 500};
    g.in_image = true;
    f.glove = g;
    block.frames.push_back(f);
  }
  return block;
}

// A pointer into `ds`: keep the vector alive while it is used.
const Detection* Find(const std::vector<Detection>& ds, const std::string& category) {
  for (const Detection& d : ds) {
    if (d.category == category) return &d;
  }
  return nullptr;
}
const Detection* Find(std::vector<Detection>&&, const std::string&) = delete;
bool Has(const std::vector<Detection>& ds, const std::string& category) {
  return Find(ds, category) != nullptr;
}

void ExpectBinomial(int hits, int n, double p, const std::string& what) {
  const double rate = static_cast<double>(hits) / n;
  EXPECT_NEAR(rate, p, 4 * std::sqrt(p * (1 - p) / n) + 1e-12) << what << ": " << hits << "/" << n;
}

// Options with false positives off (the curve tests count true bats only).
ObjectDetectorOptions NoFalse(ObjectDetectorOptions o = {}) {
  o.false_bat_probability = 0;
  o.false_glove_probability = 0;
  return o;
}

TEST(ObjectDetectorModel, BatBlurLengthIsImageSpeedTimesShutter) {
  const BlockTruth block = BatBlock({30, 40});  // 50 px per frame
  EXPECT_NEAR(BatBlurLengthPx(block, 1, kFps, kShutterS), 50 * kFps * kShutterS, 1e-9);
  // One-sided at the ends.
  EXPECT_NEAR(BatBlurLengthPx(block, 0, kFps, kShutterS), 25, 1e-9);
  BlockTruth no_bat = block;
  no_bat.frames[1].bat.reset();
  EXPECT_EQ(BatBlurLengthPx(no_bat, 1, kFps, kShutterS), 0);
}

TEST(ObjectDetectorModel, BatDetectionRateFollowsTheConfiguredCurve) {
  // Bat diameter at 10 m: 2 × r × 100 px/m. Curve p = p0 exp(-blur / (k d)).
  const int n = 2500;
  for (const auto& [p0, k] : {std::pair{0.9, 1.0}, std::pair{0.7, 2.5}}) {
    ObjectDetectorOptions o = NoFalse();
    o.bat_sharp_probability = p0;
    o.bat_blur_scale_diameters = k;
    const double diameter_px = 2 * o.bat_radius_m * kFx / kDepthM;
    for (double blur_diameters : {0.0, 0.5, 1.0, 2.0, 4.0}) {
      const double v = blur_diameters * diameter_px / (kFps * kShutterS);
      const BlockTruth block = BatBlock({v, 0});
      int hits = 0;
      for (int s = 0; s < n; ++s) {
        hits += Has(SimulateObjectFrame(block, 1, TestCamera(), o, 77 + s), "bat") ? 1 : 0;
      }
      ExpectBinomial(hits, n, p0 * std::exp(-blur_diameters / k),
                     "p0 " + std::to_string(p0) + " blur " + std::to_string(blur_diameters));
    }
  }
}

TEST(ObjectDetectorModel, BatMissedMostlyDuringAFastSwing) {
  // A bat still for 20 frames, then swung (tip at 2000 px/s, knob at 300 px/s
  // for 6 frames), then still: with the defaults the still frames are found
  // at bat_sharp_probability, the swing frames at the curve's value.
  const ObjectDetectorOptions o = NoFalse();
  const int still = 20, swing = 6;
  BlockTruth block;
  block.name = "swing";
  Eigen::Vector2d knob(600, 300), tip(680, 260);
  for (int i = 0; i < 2 * still + swing; ++i) {
    const bool moving = i >= still && i < still + swing;
    if (moving) {
      knob += Eigen::Vector2d(300 / kFps, 0);
      tip += Eigen::Vector2d(0, 2000 / kFps);
    }
    FrameTruth f;
    f.bat = Bat(knob, tip);
    block.frames.push_back(f);
  }
  block.frame_count = static_cast<int>(block.frames.size());
  const double diameter_px = 2 * o.bat_radius_m * kFx / kDepthM;
  int still_hits = 0, still_n = 0;
  double expected_swing = 0;
  int swing_hits = 0, swing_n = 0;
  for (int s = 0; s < 400; ++s) {
    const auto ds = SimulateObjectDetector(block, TestCamera(), o, 1000 + s);
    for (int i = 1; i + 1 < block.frame_count; ++i) {
      bool hit = false;
      for (const Detection& d : ds) hit = hit || (d.frame == i && d.category == "bat");
      const double blur = BatBlurLengthPx(block, i, kFps, kShutterS);
      if (blur == 0) {
        still_hits += hit;
        ++still_n;
      } else if (i > still && i < still + swing - 1) {  // full speed, both neighbours moving
        EXPECT_NEAR(blur, 2000 * kShutterS, 1e-6);
        swing_hits += hit;
        ++swing_n;
        expected_swing = o.bat_sharp_probability *
                         std::exp(-2000 * kShutterS / (o.bat_blur_scale_diameters * diameter_px));
      }
    }
  }
  ExpectBinomial(still_hits, still_n, o.bat_sharp_probability, "still");
  ExpectBinomial(swing_hits, swing_n, expected_swing, "swing");
  EXPECT_LT(expected_swing, 0.05);  // a 33 px streak of a 6.7 px bat is lost
}

TEST(ObjectDetectorModel, GloveDetectedAtItsRate) {
  const ObjectDetectorOptions o = NoFalse();
  const BlockTruth block = BatBlock({0, 0});
  int hits = 0;
  const int n = 3000;
  for (int s = 0; s < n; ++s) {
    hits += Has(SimulateObjectFrame(block, 1, TestCamera(), o, s), "glove") ? 1 : 0;
  }
  ExpectBinomial(hits, n, 0.62, "glove");
}

TEST(ObjectDetectorModel, BoxNoiseAndScoreFollowTheirModels) {
  ObjectDetectorOptions o = NoFalse();
  o.bat_sharp_probability = 1;
  o.bat_blur_scale_diameters = 0;
  o.box_noise_fraction = 0.05;
  o.score_sharp = 0.8;
  o.score_sigma = 0.03;
  o.score_blur_scale_diameters = 4;
  o.score_min = 0.1;  // keeps the blurred mean (0.29) > 6 sigma above the clamp
  // Exact box: knob (600, 300), tip (680, 260), grown by r × 100 px/m.
  const double pad = o.bat_radius_m * kFx / kDepthM;
  const double w = 80 + 2 * pad, h = 40 + 2 * pad;
  const double diameter_px = 2 * pad;
  for (double blur_diameters : {0.0, 4.0}) {
    const double v = blur_diameters * diameter_px / (kFps * kShutterS);
    const BlockTruth block = BatBlock({0, v});
    std::vector<double> dl, dr, dt, db;
    double score_sum = 0;
    const int n = 3000;
    for (int s = 0; s < n; ++s) {
      const auto ds = SimulateObjectFrame(block, 1, TestCamera(), o, s);
      const Detection* d = Find(ds, "bat");
      ASSERT_NE(d, nullptr);
      EXPECT_EQ(d->frame, 1);
      EXPECT_GE(d->score, o.score_min);
      EXPECT_LE(d->score, 1.0);
      dl.push_back((d->box.left - (600 - pad)) / w);
      dr.push_back((d->box.right - (680 + pad)) / w);
      dt.push_back((d->box.top - (260 - pad)) / h);
      db.push_back((d->box.bottom - (300 + pad)) / h);
      score_sum += d->score;
    }
    for (const auto* r : {&dl, &dr, &dt, &db}) {
      double mean = 0, ss = 0;
      for (double x : *r) mean += x / n;
      for (double x : *r) ss += (x - mean) * (x - mean);
      // Sample variance against a χ²(n-1) bound; mean within 4 standard errors.
      EXPECT_NEAR(ss / (n - 1) / (0.05 * 0.05), 1.0, 4 * std::sqrt(2.0 / (n - 1)));
      EXPECT_NEAR(mean, 0.0, 4 * 0.05 / std::sqrt(n));
    }
    // Mean score = score_sharp · exp(-blur / (k d)); the clamps lie > 5 sigma away.
    EXPECT_NEAR(score_sum / n, 0.8 * std::exp(-blur_diameters / 4), 4 * 0.03 / std::sqrt(n))
        << "blur " << blur_diameters;
  }
}

TEST(ObjectDetectorModel, FalsePositivesAtTheirRateInsideTheImage) {
  ObjectDetectorOptions o;
  o.false_bat_probability = 0.1;
  o.false_glove_probability = 0.05;
  BlockTruth empty;
  empty.name = "empty";
  empty.frames.resize(5000);
  empty.frame_count = 5000;
  const auto ds = SimulateObjectDetector(empty, TestCamera(), o, 8);
  int bats = 0, gloves = 0;
  for (const Detection& d : ds) {
    bats += d.category == "bat";
    gloves += d.category == "glove";
    EXPECT_GE(d.box.left, -0.5);
    EXPECT_LE(d.box.right, kWidth - 0.5);
    EXPECT_GE(d.box.top, -0.5);
    EXPECT_LE(d.box.bottom, kHeight - 0.5);
    EXPECT_LE(d.box.Height(), o.false_max_size * kHeight + 1e-9);
    EXPECT_GE(d.score, o.score_min);
    EXPECT_LE(d.score, o.false_score_max);
  }
  ExpectBinomial(bats, 5000, 0.1, "false bats");
  ExpectBinomial(gloves, 5000, 0.05, "false gloves");
}

TEST(ObjectDetectorModel, PerfectPresetGivesTheGeometricBoxes) {
  const ObjectDetectorOptions o = ObjectDetectorOptions::Perfect();
  const BlockTruth block = BatBlock({200, 0});  // heavily blurred: still found
  const double pad = o.bat_radius_m * kFx / kDepthM;
  const double half = o.glove_radius_m * kFx / kDepthM;
  for (int i = 0; i < 3; ++i) {
    const auto ds = SimulateObjectFrame(block, i, TestCamera(), o, 3);
    ASSERT_EQ(ds.size(), 2u);
    const Detection* bat = Find(ds, "bat");
    const Detection* glove = Find(ds, "glove");
    ASSERT_TRUE(bat && glove);
    const double x0 = 600 + 200 * (i - 1);
    EXPECT_DOUBLE_EQ(bat->box.left, x0 - pad);
    EXPECT_DOUBLE_EQ(bat->box.right, x0 + 80 + pad);
    EXPECT_DOUBLE_EQ(bat->box.top, 260 - pad);
    EXPECT_DOUBLE_EQ(bat->box.bottom, 300 + pad);
    EXPECT_EQ(bat->score, 1.0);
    EXPECT_DOUBLE_EQ(glove->box.left, 300 - half);
    EXPECT_DOUBLE_EQ(glove->box.right, 300 + half);
    EXPECT_DOUBLE_EQ(glove->box.top, 500 - half);
    EXPECT_DOUBLE_EQ(glove->box.bottom, 500 + half);
    EXPECT_EQ(glove->score, 1.0);
  }
  // Boxes are clipped to the image; an object wholly outside (or behind the
  // camera) is never reported.
  BlockTruth edge = BatBlock({0, 0});
  edge.frames[1].bat = Bat({-50, 300}, {30, 260});
  const std::vector<Detection> at_edge = SimulateObjectFrame(edge, 1, TestCamera(), o, 3);
  const Detection* clipped = Find(at_edge, "bat");
  ASSERT_NE(clipped, nullptr);
  EXPECT_EQ(clipped->box.left, -0.5);
  edge.frames[1].bat = Bat({-150, 300}, {-30, 260});
  edge.frames[1].glove->in_image = false;
  EXPECT_TRUE(SimulateObjectFrame(edge, 1, TestCamera(), o, 3).empty());
  edge.frames[1].bat = Bat({600, 300}, {680, 260}, -5.0);
  EXPECT_FALSE(Has(SimulateObjectFrame(edge, 1, TestCamera(), o, 3), "bat"));

  const nlohmann::json doc = {{"preset", "perfect"}};
  const ObjectDetectorOptions from_json = ObjectDetectorOptionsFromJson(JsonView(doc, "s.json"));
  const auto a = SimulateObjectFrame(block, 1, TestCamera(), from_json, 3);
  const auto b = SimulateObjectFrame(block, 1, TestCamera(), o, 3);
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].box.left, b[k].box.left);
    EXPECT_EQ(a[k].score, b[k].score);
  }
}

bool SameDetections(const std::vector<Detection>& a, const std::vector<Detection>& b) {
  if (a.size() != b.size()) return false;
  for (size_t k = 0; k < a.size(); ++k) {
    if (a[k].frame != b[k].frame || a[k].category != b[k].category || a[k].score != b[k].score ||
        a[k].box.left != b[k].box.left || a[k].box.top != b[k].box.top ||
        a[k].box.right != b[k].box.right || a[k].box.bottom != b[k].box.bottom) {
      return false;
    }
  }
  return true;
}

TEST(ObjectDetectorModel, DeterministicWhateverTheCallOrder) {
  BlockTruth block;
  block.name = "home";
  for (int i = 0; i < 60; ++i) {
    FrameTruth f;
    f.bat = Bat({600.0 + 3 * i, 300}, {680, 260.0 + 0.2 * i * i});
    GloveFrameTruth g;
    g.position_m = {0, 0, kDepthM};
    g.pixel = {300.0 + i, 500};
    g.in_image = true;
    f.glove = g;
    block.frames.push_back(f);
  }
  block.frame_count = 60;
  ObjectDetectorOptions o;
  o.false_bat_probability = 0.2;
  const Camera cam = TestCamera();
  const auto all = SimulateObjectDetector(block, cam, o, 9);
  EXPECT_TRUE(SameDetections(all, SimulateObjectDetector(block, cam, o, 9)));
  std::vector<Detection> backwards;
  for (int i = 59; i >= 0; --i) {
    auto f = SimulateObjectFrame(block, i, cam, o, 9);
    backwards.insert(backwards.begin(), f.begin(), f.end());
  }
  EXPECT_TRUE(SameDetections(all, backwards));
  EXPECT_FALSE(SameDetections(all, SimulateObjectDetector(block, cam, o, 10)));
  for (size_t k = 1; k < all.size(); ++k) EXPECT_LE(all[k - 1].frame, all[k].frame);
}

std::string JsonError(const nlohmann::json& doc) {
  const nlohmann::json root = {{"detectors", {{"objects", doc}}}};
  const JsonView v = JsonView(root, "scene.json").Object("detectors").Object("objects");
  try {
    ObjectDetectorOptionsFromJson(v);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ObjectDetectorModel, OptionsCheckAndJson) {
  EXPECT_NO_THROW(ObjectDetectorOptions().Check());
  EXPECT_NO_THROW(ObjectDetectorOptions::Perfect().Check());
  const nlohmann::json doc = {{"bat_sharp_probability", 0.5},
                              {"bat_blur_scale_diameters", 3},
                              {"false_glove_probability", 0},
                              {"score_min", 0.3}};
  const ObjectDetectorOptions o = ObjectDetectorOptionsFromJson(JsonView(doc, "scene.json"));
  EXPECT_EQ(o.bat_sharp_probability, 0.5);
  EXPECT_EQ(o.bat_blur_scale_diameters, 3);
  EXPECT_EQ(o.false_glove_probability, 0);
  EXPECT_EQ(o.score_min, 0.3);
  EXPECT_EQ(o.glove_sharp_probability, ObjectDetectorOptions().glove_sharp_probability);

  auto starts = [](const std::string& s, const std::string& prefix) {
    return s.rfind(prefix, 0) == 0;
  };
  EXPECT_TRUE(starts(JsonError({{"bat_sharp_probability", 1.5}}),
                     "scene.json:/detectors/objects/bat_sharp_probability: "));
  EXPECT_TRUE(
      starts(JsonError({{"bat_radius_m", 0}}), "scene.json:/detectors/objects/bat_radius_m: "));
  EXPECT_TRUE(starts(JsonError({{"false_score_max", 0.5}}),
                     "scene.json:/detectors/objects/false_score_max: "));
  EXPECT_TRUE(
      starts(JsonError({{"bat_blur", 1}}), "scene.json:/detectors/objects/bat_blur: unknown key"));
  EXPECT_TRUE(
      starts(JsonError({{"score_sigma", "x"}}), "scene.json:/detectors/objects/score_sigma: "));
  EXPECT_TRUE(starts(JsonError({{"preset", 3}}), "scene.json:/detectors/objects/preset: "));
  EXPECT_EQ(JsonError(nlohmann::json::object()), "");
}

}  // namespace
}  // namespace lego
