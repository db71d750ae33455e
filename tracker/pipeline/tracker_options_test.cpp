#include "tracker/pipeline/tracker_options.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <string>

#include "tests/support/test_util.h"
#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"

namespace lego {
namespace {

using ::lego::testing::InputErrorText;

using ::testing::HasSubstr;

// Field-by-field equality, so a failure names the field.
void ExpectSameOptions(const TrackerOptions& a, const TrackerOptions& b) {
  EXPECT_EQ(a.fmoc.k, b.fmoc.k);
  EXPECT_EQ(a.fmoc.threshold, b.fmoc.threshold);
  EXPECT_EQ(a.fmoc.threshold_n, b.fmoc.threshold_n);
  EXPECT_EQ(a.fmoc.fixed_level, b.fmoc.fixed_level);
  EXPECT_EQ(a.fmoc.min_level, b.fmoc.min_level);
  EXPECT_EQ(a.fmoc.jitter_frames, b.fmoc.jitter_frames);
  EXPECT_EQ(a.fmoc.jitter_dilation_px, b.fmoc.jitter_dilation_px);
  EXPECT_EQ(a.fmoc.min_area_px, b.fmoc.min_area_px);
  EXPECT_EQ(a.gbcv.min_dist_px, b.gbcv.min_dist_px);
  EXPECT_EQ(a.gbcv.max_dist_px, b.gbcv.max_dist_px);
  EXPECT_EQ(a.gbcv.slope_weight, b.gbcv.slope_weight);
  EXPECT_EQ(a.gbcv.distance_weight, b.gbcv.distance_weight);
  EXPECT_EQ(a.gbcv.confidence_threshold, b.gbcv.confidence_threshold);
  EXPECT_EQ(a.gbcv.merge_slope_tolerance, b.gbcv.merge_slope_tolerance);
  EXPECT_EQ(a.gbcv.merge_min_step_ratio, b.gbcv.merge_min_step_ratio);
  EXPECT_EQ(a.gbcv.max_gap_frames, b.gbcv.max_gap_frames);
  EXPECT_EQ(a.gbcv.min_track_length, b.gbcv.min_track_length);
  EXPECT_EQ(a.plane.min_speed_mph, b.plane.min_speed_mph);
  EXPECT_EQ(a.plane.max_speed_mph, b.plane.max_speed_mph);
  EXPECT_EQ(a.plane.plane_rotation_deg, b.plane.plane_rotation_deg);
  EXPECT_EQ(a.plane.plane_offset_m, b.plane.plane_offset_m);
  EXPECT_EQ(a.plane.time_speeds_at_midpoint, b.plane.time_speeds_at_midpoint);
  EXPECT_EQ(a.fit.huber_px, b.fit.huber_px);
  EXPECT_EQ(a.fit.loss, b.fit.loss);
  EXPECT_EQ(a.fit.max_iterations, b.fit.max_iterations);
  EXPECT_EQ(a.fit.y0_m, b.fit.y0_m);
  EXPECT_EQ(a.fit.release_y_m, b.fit.release_y_m);
  EXPECT_EQ(a.fit.max_pair_gap_s, b.fit.max_pair_gap_s);
  EXPECT_EQ(a.fit.min_triangulation_angle_deg, b.fit.min_triangulation_angle_deg);
  EXPECT_EQ(a.release.fit_points, b.release.fit_points);
}

// Every field away from its default (and valid).
TrackerOptions NonDefaultOptions() {
  TrackerOptions o;
  o.fmoc.k = 2;
  o.fmoc.threshold = FmocOptions::Threshold::kFixed;
  o.fmoc.threshold_n = 2.5;
  o.fmoc.fixed_level = 22.5;
  o.fmoc.min_level = 7;
  o.fmoc.jitter_frames = 5;
  o.fmoc.jitter_dilation_px = 1;
  o.fmoc.min_area_px = 9;
  o.gbcv.min_dist_px = 4.5;
  o.gbcv.max_dist_px = 150;
  o.gbcv.slope_weight = 0.8;
  o.gbcv.distance_weight = 1.2;
  o.gbcv.confidence_threshold = 1.7;
  o.gbcv.merge_slope_tolerance = 0.3;
  o.gbcv.merge_min_step_ratio = 0.6;
  o.gbcv.max_gap_frames = 7;
  o.gbcv.min_track_length = 4;
  o.plane.min_speed_mph = 55;
  o.plane.max_speed_mph = 110;
  o.plane.plane_rotation_deg = 3.5;
  o.plane.plane_offset_m = 0.12;
  o.plane.time_speeds_at_midpoint = true;
  o.fit.huber_px = 3.25;
  o.fit.loss = PitchFxLoss::kCauchy;
  o.fit.max_iterations = 50;
  o.fit.y0_m = 15.0;
  o.fit.release_y_m = 16.0;
  o.fit.max_pair_gap_s = 0.04;
  o.fit.min_triangulation_angle_deg = 2.5;
  o.release.fit_points = 9;
  return o;
}

std::string ParseError(const char* text) {
  return InputErrorText([&] { TrackerOptionsFromJson(nlohmann::json::parse(text), "opts.json"); });
}

TEST(TrackerOptions, NonDefaultOptionsAreValid) {
  EXPECT_NO_THROW(NonDefaultOptions().Check());
  EXPECT_NO_THROW(TrackerOptions().Check());
}

TEST(TrackerOptions, JsonRoundTripKeepsEveryField) {
  const TrackerOptions in = NonDefaultOptions();
  const nlohmann::json doc = nlohmann::json::parse(TrackerOptionsToJson(in).dump(2));
  EXPECT_EQ(doc.at("format"), "legotracker.tracker_options/1");
  // Enums are written by the names docs/formats.md lists.
  EXPECT_EQ(doc.at("fmoc").at("threshold"), "fixed");
  EXPECT_EQ(doc.at("fit").at("loss"), "cauchy");
  // Read over defaults: every field comes from the file.
  ExpectSameOptions(TrackerOptionsFromJson(doc, "opts.json"), in);
}

TEST(TrackerOptions, RoundTripOfEachEnumValue) {
  for (auto t : {FmocOptions::Threshold::kMeanPlusSqrtStd, FmocOptions::Threshold::kMeanPlusStd,
                 FmocOptions::Threshold::kFixed}) {
    for (auto loss : {PitchFxLoss::kSquared, PitchFxLoss::kHuber, PitchFxLoss::kCauchy}) {
      TrackerOptions in;
      in.fmoc.threshold = t;
      in.fit.loss = loss;
      // Start from different defaults, so nothing passes by accident.
      TrackerOptions other;
      other.fmoc.threshold = t == FmocOptions::Threshold::kFixed
                                 ? FmocOptions::Threshold::kMeanPlusStd
                                 : FmocOptions::Threshold::kFixed;
      other.fit.loss = loss == PitchFxLoss::kSquared ? PitchFxLoss::kCauchy : PitchFxLoss::kSquared;
      const TrackerOptions out =
          TrackerOptionsFromJson(TrackerOptionsToJson(in), "opts.json", other);
      EXPECT_EQ(out.fmoc.threshold, t);
      EXPECT_EQ(out.fit.loss, loss);
    }
  }
}

TEST(TrackerOptions, FileRoundTrip) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("lego_opts_" + std::to_string(::getpid()) + ".json"))
                               .string();
  WriteJsonFileAtomic(path, TrackerOptionsToJson(NonDefaultOptions()));
  const TrackerOptions out = ReadTrackerOptionsFile(path);
  std::filesystem::remove(path);
  ExpectSameOptions(out, NonDefaultOptions());
}

TEST(TrackerOptions, PartialFileOverridesOnlyItsKeys) {
  const nlohmann::json doc = nlohmann::json::parse(
      R"({"gbcv": {"min_dist_px": 3}, "fit": {"loss": "squared"}, "fmoc": {"threshold": "mean_plus_std"}})");
  TrackerOptions expected;
  expected.gbcv.min_dist_px = 3;
  expected.fit.loss = PitchFxLoss::kSquared;
  expected.fmoc.threshold = FmocOptions::Threshold::kMeanPlusStd;
  ExpectSameOptions(TrackerOptionsFromJson(doc, "opts.json"), expected);

  // Over non-default defaults, the unnamed keys keep those defaults.
  TrackerOptions expected2 = NonDefaultOptions();
  expected2.gbcv.min_dist_px = 3;
  expected2.fit.loss = PitchFxLoss::kSquared;
  expected2.fmoc.threshold = FmocOptions::Threshold::kMeanPlusStd;
  ExpectSameOptions(TrackerOptionsFromJson(doc, "opts.json", NonDefaultOptions()), expected2);

  // An empty object changes nothing.
  ExpectSameOptions(TrackerOptionsFromJson(nlohmann::json::object(), "opts.json"),
                    TrackerOptions{});
}

TEST(TrackerOptions, MisspelledKeyIsRejectedNamingItsPath) {
  const std::string msg = ParseError(R"({"gbcv": {"min_dsit_px": 4}})");
  EXPECT_THAT(msg, HasSubstr("opts.json:/gbcv/min_dsit_px"));
  EXPECT_THAT(msg, HasSubstr("unknown option"));
  // The message lists what would have been accepted.
  EXPECT_THAT(msg, HasSubstr("min_dist_px"));
  // The same for a section name.
  const std::string section = ParseError(R"({"gbvc": {"min_dist_px": 4}})");
  EXPECT_THAT(section, HasSubstr("opts.json:/gbvc"));
  EXPECT_THAT(section, HasSubstr("unknown option"));
}

TEST(TrackerOptions, RenamedFirstMovementKeysAreRefusedPointingToTheNewKey) {
  const std::string b = ParseError(R"({"first_movement": {"b": 1.5}})");
  EXPECT_THAT(b, HasSubstr("opts.json:/first_movement/b"));
  EXPECT_THAT(b, HasSubstr("renamed"));
  EXPECT_THAT(b, HasSubstr("\"leg_radius_factor\""));
  EXPECT_THAT(b, HasSubstr("opts.json:/first_movement/leg_radius_factor"));
  const std::string p = ParseError(R"({"first_movement": {"refine": true, "p": 4}})");
  EXPECT_THAT(p, HasSubstr("opts.json:/first_movement/p"));
  EXPECT_THAT(p, HasSubstr("renamed"));
  EXPECT_THAT(p, HasSubstr("\"refine_half_window\""));
  // The new keys are read and written.
  const TrackerOptions o = TrackerOptionsFromJson(
      nlohmann::json::parse(
          R"({"first_movement": {"leg_radius_factor": 1.5, "refine_half_window": 4}})"),
      "opts.json");
  EXPECT_EQ(o.players.first_movement.leg_radius_factor, 1.5);
  EXPECT_EQ(o.players.first_movement.refine_half_window, 4);
  const nlohmann::json written = TrackerOptionsToJson(o).at("first_movement");
  EXPECT_EQ(written.at("leg_radius_factor"), 1.5);
  EXPECT_EQ(written.at("refine_half_window"), 4);
  EXPECT_FALSE(written.contains("b") || written.contains("p")) << written.dump();
}

TEST(TrackerOptions, BrokenConstraintIsRejectedNamingTheSection) {
  const std::string msg = ParseError(R"({"fmoc": {"k": 0}})");
  EXPECT_THAT(msg, HasSubstr("opts.json:/fmoc"));
  EXPECT_THAT(msg, HasSubstr("k"));
  EXPECT_THAT(msg, HasSubstr(">= 1"));
  // A constraint between two fields, one from the file and one default
  // (max_dist_px = 1e6): min_dist_px must stay below it.
  const std::string cross = ParseError(R"({"gbcv": {"min_dist_px": 2e6}})");
  EXPECT_THAT(cross, HasSubstr("opts.json:/gbcv"));
  EXPECT_THAT(cross, HasSubstr("max_dist_px"));
  const std::string release = ParseError(R"({"release": {"fit_points": 2}})");
  EXPECT_THAT(release, HasSubstr("opts.json:/release"));
  EXPECT_THAT(release, HasSubstr("fit_points"));
}

TEST(TrackerOptions, WrongTypesAndNamesAreRejected) {
  const std::string type = ParseError(R"({"fmoc": {"k": "two"}})");
  EXPECT_THAT(type, HasSubstr("opts.json:/fmoc/k"));
  EXPECT_THAT(type, HasSubstr("expected an integer"));
  const std::string fraction = ParseError(R"({"gbcv": {"max_gap_frames": 2.5}})");
  EXPECT_THAT(fraction, HasSubstr("opts.json:/gbcv/max_gap_frames"));
  EXPECT_THAT(fraction, HasSubstr("expected an integer"));
  const std::string flag = ParseError(R"({"plane": {"time_speeds_at_midpoint": 1}})");
  EXPECT_THAT(flag, HasSubstr("opts.json:/plane/time_speeds_at_midpoint"));
  EXPECT_THAT(flag, HasSubstr("expected true or false"));
  const std::string loss = ParseError(R"({"fit": {"loss": "l1"}})");
  EXPECT_THAT(loss, HasSubstr("opts.json:/fit/loss"));
  EXPECT_THAT(loss, HasSubstr("expected one of \"squared\", \"huber\", \"cauchy\""));
  const std::string section = ParseError(R"({"fmoc": 3})");
  EXPECT_THAT(section, HasSubstr("opts.json:/fmoc"));
  EXPECT_THAT(section, HasSubstr("expected an object"));
  const std::string format = ParseError(R"({"format": "legotracker.scene/1"})");
  EXPECT_THAT(format, HasSubstr("opts.json:/format"));
  EXPECT_THAT(format, HasSubstr("legotracker.tracker_options/1"));
  const std::string root = ParseError(R"([1, 2])");
  EXPECT_THAT(root, HasSubstr("opts.json"));
  EXPECT_THAT(root, HasSubstr("expected a JSON object"));
}

}  // namespace
}  // namespace lego
