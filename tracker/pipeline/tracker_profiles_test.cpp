#include "tracker/pipeline/tracker_profiles.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/units.h"
#include "tracker/pipeline/tracker_options_source.h"
#include "tracker/players/joint_trajectory.h"

namespace lego {
namespace {

// The amplitude of the f_hz component of y over [from, to) (whole periods).
double Amplitude(const std::vector<double>& y, double f_hz, double fps, int from, int to) {
  double ss = 0, sc = 0;
  for (int i = from; i < to; ++i) {
    const double w = 2 * kPi * f_hz * i / fps;
    ss += y[i] * std::sin(w);
    sc += y[i] * std::cos(w);
  }
  return 2 * std::hypot(ss, sc) / (to - from);
}

// The authors' filter call is butter(5, cutoff=1, fs=20): a normalised cutoff
// of 1 / (20 / 2) = 0.1 of Nyquist, applied to their 30 fps series, i.e.
// 0.1 * 15 Hz = 1.5 Hz. One pass of the paper profile's filter must be -3 dB
// (gain 1 / sqrt 2) there, at 30 fps and at 120 fps (the same time scale),
// and forward-backward -6 dB (gain 1 / 2).
TEST(TrackerProfiles, PaperJointFilterIsMinus3dBAtTheAuthorsCutoff) {
  const TrackerOptions paper = TrackerProfileOptions("paper", "test");
  const JointFilterOptions& filter = paper.players.joint_filter;
  EXPECT_EQ(filter.order, 5);
  const double authors_cutoff_hz = 1.0 / (20.0 / 2.0) * (30.0 / 2.0);
  for (double fps : {30.0, 120.0}) {
    SCOPED_TRACE(fps);
    const auto sos = DesignButterworthLowPass(filter.order, filter.cutoff_hz, fps);
    const int period = static_cast<int>(std::lround(fps / authors_cutoff_hz));  // 20 or 80
    const int n = 400 * period;
    std::vector<double> x(n);
    for (int i = 0; i < n; ++i) x[i] = std::sin(2 * kPi * authors_cutoff_hz * i / fps);
    const int from = 20 * period, to = n - 20 * period;
    EXPECT_NEAR(Amplitude(FilterOnce(sos, x), authors_cutoff_hz, fps, from, to), 1 / std::sqrt(2.0),
                2e-3);
    EXPECT_NEAR(Amplitude(FilterForwardBackward(sos, x), authors_cutoff_hz, fps, from, to), 0.5,
                2e-3);
  }
}

TEST(TrackerProfiles, PaperProfileSelectsThePublishedMethod) {
  const TrackerOptions p = TrackerProfileOptions("paper", "test");
  EXPECT_EQ(p.profile, "paper");
  EXPECT_EQ(p.gbcv.method, GbcvOptions::Method::kOnline);
  EXPECT_EQ(p.fmoc.node_position, FmocOptions::NodePosition::kBoxCentre);
  EXPECT_EQ(p.fmoc.min_level, 0);
  EXPECT_FALSE(p.view_defaults.enabled);
  EXPECT_FALSE(p.extension.enabled);
  EXPECT_FALSE(p.pitch_selection.enabled);
  EXPECT_FALSE(p.gbcv.split_by_contrast_sign);
  EXPECT_FALSE(p.players.first_movement.follow_rising_leg);
  EXPECT_EQ(p.players.batter_events.first_step_method, FirstStepMethod::kGradientThreshold);
  EXPECT_EQ(p.players.batter_events.leg_lift_after_release_max, -1);
  EXPECT_FALSE(p.players.bat.motion_base_at_wrists);
  EXPECT_NO_THROW(p.Check());
}

// scenes/profiles/default.json lists every option; it must be the compiled
// defaults, or a user reading it would be misled.
TEST(TrackerProfiles, DefaultProfileFileIsTheCompiledDefaults) {
  nlohmann::json file = TrackerProfileDocument("default", "test");
  nlohmann::json compiled = TrackerOptionsToJson(TrackerOptions{});
  compiled.erase("profile");
  EXPECT_EQ(file, compiled);
}

TEST(TrackerProfiles, ADocumentNamingAProfileStartsFromIt) {
  const TrackerOptions o = TrackerOptionsFromJson(
      {{"profile", "paper"}, {"gbcv", {{"confidence_threshold", 1.7}}}}, "doc.json");
  EXPECT_EQ(o.profile, "paper");
  EXPECT_EQ(o.gbcv.method, GbcvOptions::Method::kOnline);  // from the profile
  EXPECT_DOUBLE_EQ(o.gbcv.confidence_threshold, 1.7);      // the document's key wins
  // Back to the default profile resets the profile's keys.
  const TrackerOptions back = TrackerOptionsFromJson({{"profile", "default"}}, "doc.json", o);
  EXPECT_EQ(back.gbcv.method, GbcvOptions::Method::kGlobal);
  EXPECT_DOUBLE_EQ(back.gbcv.confidence_threshold, 1.8);
  try {
    TrackerOptionsFromJson({{"profile", "papers"}}, "doc.json");
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("doc.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("\"paper\""), std::string::npos) << e.what();
  }
}

TEST(TrackerProfiles, CommandLineProfileWinsOverAFilesProfileButNotItsKeys) {
  TrackerOptionsSource source;
  source.profile = "paper";
  source.Overlay({{"profile", "default"}, {"gbcv", {{"min_dist_px", 6}}}}, "scene.json");
  const TrackerOptions o = source.Resolve(nullptr);
  EXPECT_EQ(o.profile, "paper");
  EXPECT_EQ(o.gbcv.method, GbcvOptions::Method::kOnline);
  EXPECT_DOUBLE_EQ(o.gbcv.min_dist_px, 6);
  EXPECT_THROW(
      [] {
        TrackerOptionsSource bad;
        bad.profile = "nope";
        bad.Resolve(nullptr);
      }(),
      InputError);
}

}  // namespace
}  // namespace lego
