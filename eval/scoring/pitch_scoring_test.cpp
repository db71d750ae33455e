#include "eval/scoring/pitch_scoring.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tracker/core/units.h"

namespace lego {
namespace {

constexpr double kRpmPerRadS = 60 / (2 * kPi);

TEST(PitchScoring, TransverseSpinIsThePartAcrossTheVelocity) {
  const Eigen::Vector3d v(0, -40, 0);
  EXPECT_NEAR(TransverseSpinRpm({100, 0, 0}, v), 100 * kRpmPerRadS, 1e-9);
  EXPECT_NEAR(TransverseSpinRpm({0, -100, 0}, v), 0.0, 1e-9);                // pure gyro
  EXPECT_NEAR(TransverseSpinRpm({30, 55, -40}, v), 50 * kRpmPerRadS, 1e-9);  // |(30, -40)|
}

TEST(PitchScoring, LiftEquivalentSpinLiftsLikeTheTrueOne) {
  // The lift law by hand: CL(S) = 1.12 S / (0.583 + 2.333 S).
  auto cl = [](double s) { return 1.12 * s / (0.583 + 2.333 * s); };
  const double r = 0.0369, speed = 38;
  const Eigen::Vector3d v(0, -speed, 0);
  // Pure transverse spin: its own equivalent.
  EXPECT_NEAR(LiftEquivalentTransverseSpinRpm({200, 0, 0}, v, speed, r), 200 * kRpmPerRadS, 1e-6);
  // Half gyro: the equivalent's lift equals the true lift CL(S_total) * share.
  const Eigen::Vector3d omega(150, -150, 0);
  const double eq = LiftEquivalentTransverseSpinRpm(omega, v, speed, r) / kRpmPerRadS;
  const double s_total = r * omega.norm() / speed;
  EXPECT_NEAR(cl(r * eq / speed), cl(s_total) * 150 / omega.norm(), 1e-12);
  EXPECT_LT(eq, 150.0);  // less transverse spin lifts as much without the gyro part
}

// A truth and a track built by hand (numbers worked in the comments).
TEST(PitchScoring, ClocksPlateExtensionAndSpinAgainstHandWorkedTruth) {
  Truth truth;
  BlockTruth home, first;
  home.name = "home";
  home.fps = 120;
  home.clock_offset_s = 0.001;
  first.name = "first";
  first.fps = 120;
  first.clock_offset_s = 0.0042;
  truth.blocks = {home, first};
  truth.plate_crossing_m = {0.3, 0.75};
  truth.release_m = {-0.5, 16.5, 1.8};
  truth.release_velocity_m_s = {0, -40, 0};
  truth.spin_rad_s = {-200, 0, 0};  // backspin for a ball moving along -y
  truth.pitchfx.v0_m_s = {0, -39, 0};
  truth.pitchfx.p0_m = {0, kPitchFxY0, 1.5};
  truth.ball_radius_m = 0.0369;

  MultiBlockTrack m;
  m.ok = true;
  m.clock_reference = "home";
  m.clocks = {{"home", false, 0.0, 0.0, 0.0, std::nan(""), 0},
              {"first", true, 0.0, 0.0125, 0.0125, 1e-4, 1}};
  StatcastPitch sc;
  sc.plate_x = 1.0;
  sc.plate_z = 2.5;
  sc.release_extension = 6.0;
  m.statcast = sc;
  PhysicalFitTrack p;
  p.ok = true;
  p.spin_rate_transverse_rpm = 1.1 * 200 * kRpmPerRadS;
  p.spin_axis_deg = 190;  // truth: backspin, 180
  m.physical = p;

  const PitchScores s = ScorePitch(truth, m);
  ASSERT_EQ(s.clocks.size(), 1u);
  EXPECT_EQ(s.clocks[0].block, "first");
  // (0.0125 - 0) - (0.0042 - 0.001) = 0.0093 s = 1.116 frames.
  EXPECT_NEAR(s.clocks[0].error_frames, 1.116, 1e-9);
  // 1 ft = 0.3048 m against 0.3 m: 0.0048 m = 0.18898 in; 2.5 ft = 0.762 m
  // against 0.75 m: 0.012 m = 0.47244 in.
  EXPECT_NEAR(*s.plate_x_error_in, 0.0048 / 0.0254, 1e-9);
  EXPECT_NEAR(*s.plate_z_error_in, 0.012 / 0.0254, 1e-9);
  EXPECT_NEAR(*s.plate_error_in, std::hypot(0.0048, 0.012) / 0.0254, 1e-9);
  // Release 16.5 m = 54.1339 ft from the plate: 6.3661 ft of extension.
  EXPECT_NEAR(*s.release_extension_error_ft, 6.0 - (60.5 - 16.5 / 0.3048), 1e-9);
  EXPECT_NEAR(*s.spin_rate_transverse_truth_rpm, 200 * kRpmPerRadS, 1e-9);
  EXPECT_NEAR(*s.spin_rate_error_pct, 10.0, 1e-9);
  EXPECT_NEAR(*s.spin_axis_truth_deg, 180.0, 1e-9);
  EXPECT_NEAR(*s.spin_axis_error_deg, 10.0, 1e-9);
}

TEST(PitchScoring, AxisErrorsWrapAroundTheClock) {
  Truth truth;
  truth.release_velocity_m_s = {0, -40, 0};
  // Lift straight down (topspin, axis 0): omega along +x.
  truth.spin_rad_s = {200, 0, 0};
  truth.pitchfx.v0_m_s = {0, -39, 0};
  truth.pitchfx.p0_m = {0, kPitchFxY0, 1.5};
  truth.ball_radius_m = 0.0369;
  MultiBlockTrack m;
  m.ok = true;
  PhysicalFitTrack p;
  p.ok = true;
  p.spin_rate_transverse_rpm = 1900;
  p.spin_axis_deg = 350;
  m.physical = p;
  const PitchScores s = ScorePitch(truth, m);
  EXPECT_NEAR(*s.spin_axis_truth_deg, 0.0, 1e-9);
  EXPECT_NEAR(*s.spin_axis_error_deg, -10.0, 1e-9);
  EXPECT_FALSE(s.plate_error_in.has_value());  // no Statcast record
}

}  // namespace
}  // namespace lego
