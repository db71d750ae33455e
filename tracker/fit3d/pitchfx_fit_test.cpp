#include "tracker/fit3d/pitchfx_fit.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "tracker/core/input_error.h"
#include "tracker/core/random_streams.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

// Two unsynchronised blocks placed like PITCHf/x's (high home, high first), at
// 120 fps and 4K. Error budget of the start speed for 0.5 px noise: the side
// view spans the 16.4 m flight over ~3840 px (4.7 mm/px, so 2.4 mm per point);
// a quadratic fit's slope at the end of its window has variance 192 sigma^2 /
// (n T^2) (n ~ 50 points, T ~ 0.43 s), i.e. sigma_v ~ 0.011 m/s ~ 0.025 mph:
// 0.1 mph is four sigma. (At 60 fps and 1920 px the same budget gives ~0.07 mph.)
std::vector<Camera> Rig() {
  Camera home = Camera::LookAt("home", {0.6, -15.0, 8.0}, {0.0, 7.0, 0.8}, 3840, 2160, 30.0);
  home.distortion = {-0.08, 0.02, 0.0005, -0.0007, 0.001};
  home.fps = 120;
  home.clock_offset_s = 0.0;
  home.shutter_s = 0.002;
  Camera first = Camera::LookAt("first", {20.0, 4.0, 9.0}, {0.0, 9.0, 1.2}, 3840, 2160, 50.0);
  first.distortion = {0.05, -0.01, -0.0004, 0.0003, 0.0};
  first.fps = 120;
  first.clock_offset_s = 0.0031;  // not aligned with home
  first.shutter_s = 0.002;
  return {home, first};
}

// A 90 mph class fastball; t0 = 0.5 s at 50 ft.
PitchFx9 Truth() {
  PitchFx9 f;
  f.t0_s = 0.5;
  f.p0_m = {-0.35, kPitchFxY0, 1.75};
  f.v0_m_s = {1.5, -40.5, -1.8};
  f.a_m_s2 = {-3.2, 8.8, -5.5};
  return f;
}

// Exact projections of every frame of each block while the ball flies from
// 55 ft to the front of the plate.
std::vector<BlockObservation> Observe(const std::vector<Camera>& cams, const PitchFx9& truth) {
  const double t_begin = *truth.TimeAtY(55 * kMetersPerFoot);
  const double t_end = *truth.TimeAtY(kPitchFxPlateY);
  std::vector<BlockObservation> obs;
  for (size_t b = 0; b < cams.size(); ++b) {
    for (int i = 0; i < 200; ++i) {
      const double t = cams[b].FrameMidTime(i);
      if (t < t_begin || t > t_end) continue;
      const auto px = cams[b].ProjectToPixel(truth.PositionAt(t));
      EXPECT_TRUE(px && cams[b].InImage(*px)) << "block " << b << " t " << t << " px "
                                              << (px ? px->transpose() : Eigen::RowVector2d(0, 0));
      obs.push_back({static_cast<int>(b), t, *px});
    }
  }
  return obs;
}

TEST(PitchFxFit, ExactTrackRecoversTheNineParameters) {
  const std::vector<Camera> cams = Rig();
  const PitchFx9 truth = Truth();
  const std::vector<BlockObservation> obs = Observe(cams, truth);
  ASSERT_GE(obs.size(), 40u);
  const PitchFxFitResult r = FitPitchFx(obs, cams);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_EQ(r.initial.source, PitchFxInitialSource::kTriangulation);
  EXPECT_NEAR(r.pitchfx.t0_s, truth.t0_s, 1e-6);
  EXPECT_EQ(r.pitchfx.p0_m.y(), kPitchFxY0);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(r.pitchfx.p0_m(k), truth.p0_m(k), 1e-6) << "p0 " << k;
    EXPECT_NEAR(r.pitchfx.v0_m_s(k), truth.v0_m_s(k), 1e-6) << "v0 " << k;
    EXPECT_NEAR(r.pitchfx.a_m_s2(k), truth.a_m_s2(k), 1e-6) << "a " << k;
  }
  for (double rms : r.rms_px) EXPECT_LT(rms, 1e-6);
  EXPECT_EQ(r.observations_per_block[0] + r.observations_per_block[1],
            static_cast<int>(obs.size()));
  EXPECT_EQ(r.outliers, 0);
  // Release speed at 54 ft by default, at a given time otherwise: |v| of the truth there.
  EXPECT_EQ(r.release_method, "release_y");
  const double t54 = *truth.TimeAtY(54 * kMetersPerFoot);
  EXPECT_NEAR(r.release_time_s, t54, 1e-6);
  EXPECT_NEAR(r.release_speed_mps, truth.VelocityAt(t54).norm(), 1e-6);
  const PitchFxFitResult given = FitPitchFx(obs, cams, {}, 0.45);
  EXPECT_EQ(given.release_method, "given");
  EXPECT_NEAR(given.release_speed_mps, truth.VelocityAt(0.45).norm(), 1e-6);
}

TEST(PitchFxFit, GaussianNoiseKeepsStartSpeedWithinATenthOfAMph) {
  const std::vector<Camera> cams = Rig();
  const PitchFx9 truth = Truth();
  std::vector<BlockObservation> obs = Observe(cams, truth);
  pcg32 rng(20240611, 1);
  for (BlockObservation& o : obs) {
    const double nx = 0.5 * StandardNormal(rng);
    const double ny = 0.5 * StandardNormal(rng);
    o.pixel += Eigen::Vector2d(nx, ny);
  }
  const PitchFxFitResult r = FitPitchFx(obs, cams);
  ASSERT_TRUE(r.ok) << r.reason;
  const double err_mph = MpsToMph(std::abs(r.pitchfx.StartSpeed() - truth.StartSpeed()));
  EXPECT_LT(err_mph, 0.1);
  // RMS of 2D Gaussian noise with sigma 0.5 px per axis is 0.5 sqrt(2) = 0.71 px.
  for (double rms : r.rms_px) EXPECT_NEAR(rms, 0.5 * std::sqrt(2.0), 0.2);
  RecordProperty("start_speed_error_mph", std::to_string(err_mph));
  std::printf("[   info   ] 0.5 px noise: start speed error %.4f mph, rms %.3f / %.3f px\n",
              err_mph, r.rms_px[0], r.rms_px[1]);
}

TEST(PitchFxFit, RobustLossSurvivesTenPercentOutliers) {
  const std::vector<Camera> cams = Rig();
  const PitchFx9 truth = Truth();
  std::vector<BlockObservation> obs = Observe(cams, truth);
  pcg32 rng(7, 1);
  int outliers = 0;
  for (size_t i = 0; i < obs.size(); ++i) {
    const double nx = 0.5 * StandardNormal(rng);
    const double ny = 0.5 * StandardNormal(rng);
    obs[i].pixel += Eigen::Vector2d(nx, ny);
    if (i % 10 == 3) {  // every tenth observation 50 px off in a random direction
      const double a = UniformRange(rng, 0.0, 2 * kPi);
      obs[i].pixel += 50.0 * Eigen::Vector2d(std::cos(a), std::sin(a));
      ++outliers;
    }
  }
  for (PitchFxLoss loss : {PitchFxLoss::kHuber, PitchFxLoss::kCauchy}) {
    PitchFxFitOptions options;
    options.loss = loss;
    const PitchFxFitResult r = FitPitchFx(obs, cams, options);
    ASSERT_TRUE(r.ok) << r.reason;
    const double err_mph = MpsToMph(std::abs(r.pitchfx.StartSpeed() - truth.StartSpeed()));
    EXPECT_LT(err_mph, 0.3) << PitchFxInitialSourceName(r.initial.source);
    EXPECT_EQ(r.outliers, outliers);
    std::printf("[   info   ] %d outliers of 50 px, %s loss: start speed error %.4f mph\n",
                outliers, loss == PitchFxLoss::kHuber ? "Huber" : "Cauchy", err_mph);
  }
  PitchFxFitOptions squared;
  squared.loss = PitchFxLoss::kSquared;
  const PitchFxFitResult plain = FitPitchFx(obs, cams, squared);
  ASSERT_TRUE(plain.ok);
  std::printf("[   info   ] same outliers, squared loss: start speed error %.4f mph\n",
              MpsToMph(std::abs(plain.pitchfx.StartSpeed() - truth.StartSpeed())));
}

TEST(PitchFxFit, OneBlockStartsFromThePlane) {
  const std::vector<Camera> cams = Rig();
  const std::vector<BlockObservation> obs = Observe({cams[1]}, Truth());
  const auto guess = InitialPitchFxGuess(obs, {cams[1]});
  ASSERT_TRUE(guess.has_value());
  EXPECT_EQ(guess->source, PitchFxInitialSource::kPlane);
  // The plane point lies on the ray, at x = 0; the truth is within 0.5 m of x = 0.
  EXPECT_NEAR(guess->pitchfx.p0_m.x(), 0.0, 1e-6);
  EXPECT_NEAR(guess->pitchfx.StartSpeed(), Truth().StartSpeed(), 0.05 * Truth().StartSpeed());
}

TEST(PitchFxFit, InitialGuessInterpolatesAcrossUnsyncedClocks) {
  const std::vector<Camera> cams = Rig();
  const PitchFx9 truth = Truth();
  const auto guess = InitialPitchFxGuess(Observe(cams, truth), cams);
  ASSERT_TRUE(guess.has_value());
  EXPECT_EQ(guess->source, PitchFxInitialSource::kTriangulation);
  EXPECT_GE(guess->points, 20);
  // Linear interpolation of pixels over 1/60 s is only approximate: a guess, not the answer.
  EXPECT_NEAR(guess->pitchfx.StartSpeed(), truth.StartSpeed(), 0.5);
  EXPECT_NEAR(guess->pitchfx.t0_s, truth.t0_s, 0.01);
}

TEST(PitchFxFit, RejectsBadInput) {
  const std::vector<Camera> cams = Rig();
  std::vector<BlockObservation> obs = Observe(cams, Truth());
  obs[2].block = 5;
  EXPECT_THROW(FitPitchFx(obs, cams), InputError);
  PitchFxFitOptions o;
  o.huber_px = 0;
  EXPECT_THROW(o.Check(), InputError);
  o = {};
  o.max_iterations = 0;
  EXPECT_THROW(o.Check(), InputError);
  const PitchFxFitResult few = FitPitchFx({obs[0], obs[1]}, cams);
  EXPECT_FALSE(few.ok);
  EXPECT_FALSE(few.reason.empty());
}

TEST(PitchFxFit, ImplausibleFitsAreRefusedWithTheReason) {
  const std::vector<Camera> cams = Rig();
  // The same flight at 280 m/s (626 mph): fitted exactly, refused by speed.
  PitchFx9 fast = Truth();
  fast.v0_m_s = {0.2, -280.0, -0.5};
  fast.a_m_s2 = {0, 0, -9.8};
  const PitchFxFitResult too_fast = FitPitchFx(Observe(cams, fast), cams);
  EXPECT_FALSE(too_fast.ok);
  EXPECT_THAT(too_fast.reason, ::testing::HasSubstr("release speed 62"));
  EXPECT_THAT(too_fast.reason, ::testing::HasSubstr("fit.max_release_speed_mph"));
  // A higher limit accepts it: the refusal is the limit, not the fit.
  PitchFxFitOptions lenient;
  lenient.max_release_speed_mph = 700;
  EXPECT_TRUE(FitPitchFx(Observe(cams, fast), cams, lenient).ok);
  // The flight releases at z(54 ft) of the truth: a height limit below it
  // refuses the fit, one above it accepts it; likewise the side limit.
  const PitchFx9 truth = Truth();
  const double release_z = truth.PositionAt(*truth.TimeAtY(54 * kMetersPerFoot)).z();
  PitchFxFitOptions low;
  low.max_release_height_m = release_z - 0.05;
  const PitchFxFitResult too_high = FitPitchFx(Observe(cams, truth), cams, low);
  EXPECT_FALSE(too_high.ok);
  EXPECT_THAT(too_high.reason, ::testing::HasSubstr("release height"));
  low.max_release_height_m = release_z + 0.05;
  EXPECT_TRUE(FitPitchFx(Observe(cams, truth), cams, low).ok);
  PitchFxFitOptions narrow;
  narrow.max_release_side_m = 0.1;  // the truth releases ~0.35 m left of centre
  EXPECT_THAT(FitPitchFx(Observe(cams, truth), cams, narrow).reason,
              ::testing::HasSubstr("beside the plate"));
  // A wrong track in one block (the second block's pixels in reverse time
  // order) fits few of its pixels: refused by max_outlier_share.
  std::vector<BlockObservation> obs = Observe(cams, Truth());
  std::vector<Eigen::Vector2d> second;
  for (const auto& o : obs) {
    if (o.block == 1) second.push_back(o.pixel);
  }
  size_t k = second.size();
  for (auto& o : obs) {
    if (o.block == 1) o.pixel = second[--k];
  }
  // (The other limits opened, so that this one is what refuses it.)
  PitchFxFitOptions only_outliers;
  only_outliers.max_release_speed_mph = 1e4;
  only_outliers.max_release_side_m = 1e4;
  only_outliers.min_release_height_m = -1e4;
  only_outliers.max_release_height_m = 1e4;
  const PitchFxFitResult wrong = FitPitchFx(obs, cams, only_outliers);
  EXPECT_FALSE(wrong.ok);
  EXPECT_THAT(wrong.reason, ::testing::HasSubstr("outliers"));
}

// A block whose recorder started at an unknown moment: the fit is given
// times on its wrong clock (the reported offset is off by `error_frames`) and
// must find the correction that puts it back on the reference block's clock.
struct ClockCase {
  double error_frames;
  double noise_px;
};

PitchFxFitResult FitWithWrongClock(const ClockCase& c, std::vector<Camera>* cams) {
  *cams = Rig();
  const std::vector<BlockObservation> exact = Observe(*cams, Truth());
  (*cams)[1].clock_offset_known = false;
  const double error_s = c.error_frames / (*cams)[1].fps;
  std::vector<BlockObservation> given = exact;
  pcg32 rng(91, static_cast<uint64_t>(std::abs(c.error_frames) * 1000));
  for (BlockObservation& o : given) {
    if (o.block == 1) o.time_s += error_s;
    o.pixel += c.noise_px * Eigen::Vector2d(StandardNormal(rng), StandardNormal(rng));
  }
  return FitPitchFx(given, *cams);
}

TEST(PitchFxFitClock, ExactTracksGiveTheClockErrorBackForAnyOffsetInTheSearch) {
  for (double error_frames : {1.3, -2.0, 0.45, 3.4}) {
    SCOPED_TRACE(error_frames);
    std::vector<Camera> cams;
    const PitchFxFitResult fit = FitWithWrongClock({error_frames, 0.0}, &cams);
    ASSERT_TRUE(fit.ok) << fit.reason;
    EXPECT_EQ(fit.clock_reference, 0);
    ASSERT_EQ(fit.clock_offsets.size(), 2u);
    EXPECT_FALSE(fit.clock_offsets[0].estimated);
    EXPECT_EQ(fit.clock_offsets[0].correction_s, 0.0);
    EXPECT_TRUE(fit.clock_offsets[1].estimated);
    // The correction undoes the error: -error / fps, to a microsecond.
    EXPECT_NEAR(fit.clock_offsets[1].correction_s, -error_frames / cams[1].fps, 1e-6);
    EXPECT_EQ(fit.clock_offsets[1].coarse_frames, -static_cast<int>(std::lround(error_frames)));
    EXPECT_NEAR(MpsToMph(fit.pitchfx.StartSpeed()), MpsToMph(Truth().StartSpeed()), 1e-3);
  }
}

TEST(PitchFxFitClock, RollingShutterRowTimesAndAnUnknownClockTogether) {
  // Both blocks read their rows over 15 ms: each observation's time is its
  // row's mid-exposure (Camera::PixelMidTime), found by iterating projection
  // and row time; the unknown clock of block 1 is off by 2.6 frames.
  std::vector<Camera> cams = Rig();
  for (Camera& c : cams) c.rolling_shutter_s = 0.015;
  const PitchFx9 truth = Truth();
  const double t_begin = *truth.TimeAtY(55 * kMetersPerFoot);
  const double t_end = *truth.TimeAtY(kPitchFxPlateY);
  const double error_s = 2.6 / cams[1].fps;
  std::vector<BlockObservation> given;
  for (size_t b = 0; b < cams.size(); ++b) {
    for (int i = 0; i < 200; ++i) {
      double t = cams[b].FrameMidTime(i);
      Eigen::Vector2d px = *cams[b].ProjectToPixel(truth.PositionAt(t));
      for (int k = 0; k < 5; ++k) {
        t = cams[b].PixelMidTime(i, px);
        px = *cams[b].ProjectToPixel(truth.PositionAt(t));
      }
      if (t < t_begin || t > t_end || !cams[b].InImage(px)) continue;
      given.push_back({static_cast<int>(b), t + (b == 1 ? error_s : 0.0), px});
    }
  }
  cams[1].clock_offset_known = false;
  const PitchFxFitResult fit = FitPitchFx(given, cams);
  ASSERT_TRUE(fit.ok) << fit.reason;
  EXPECT_NEAR(fit.clock_offsets[1].correction_s, -error_s, 1e-6);
  EXPECT_NEAR(MpsToMph(fit.pitchfx.StartSpeed()), MpsToMph(truth.StartSpeed()), 1e-3);
}

TEST(PitchFxFitClock, AnOffsetBeyondTheSearchIsRefusedWithTheOptionToWiden) {
  // 6 frames off with the default search of +-4: the best whole frame is the
  // edge, so the fit must not be trusted; with a search of +-8 it is found.
  std::vector<Camera> cams;
  const PitchFxFitResult refused = FitWithWrongClock({6.0, 0.0}, &cams);
  EXPECT_FALSE(refused.ok);
  EXPECT_NE(refused.reason.find("fit.clock_search_frames"), std::string::npos) << refused.reason;
  cams = Rig();
  const std::vector<BlockObservation> exact = Observe(cams, Truth());
  cams[1].clock_offset_known = false;
  std::vector<BlockObservation> given = exact;
  for (BlockObservation& o : given) {
    if (o.block == 1) o.time_s += 6.0 / cams[1].fps;
  }
  PitchFxFitOptions wide;
  wide.clock_search_frames = 8;
  const PitchFxFitResult found = FitPitchFx(given, cams, wide);
  ASSERT_TRUE(found.ok) << found.reason;
  EXPECT_NEAR(found.clock_offsets[1].correction_s, -6.0 / cams[1].fps, 1e-6);
}

TEST(PitchFxFitClock, NoisyTracksKeepTheClockWithinAFewHundredthsOfAFrame) {
  // 0.5 px noise on ~100 points per block: the offset's standard error is a
  // few thousandths of a frame, so 0.02 frame is several sigma; the reported
  // sd must be of that order too (not zero, not larger than the bound).
  std::vector<Camera> cams;
  const PitchFxFitResult fit = FitWithWrongClock({-1.6, 0.5}, &cams);
  ASSERT_TRUE(fit.ok) << fit.reason;
  const double error_frames = (fit.clock_offsets[1].correction_s - 1.6 / cams[1].fps) * cams[1].fps;
  EXPECT_LT(std::abs(error_frames), 0.02);
  const double sd_frames = fit.clock_offsets[1].sd_s * cams[1].fps;
  EXPECT_GT(sd_frames, 0.0);
  EXPECT_LT(sd_frames, 0.02);
  EXPECT_NEAR(MpsToMph(fit.pitchfx.StartSpeed()), MpsToMph(Truth().StartSpeed()), 0.1);
}

TEST(PitchFxFitClock, KnownClocksAreNotTouchedAndTheCovarianceMatchesTheNoise) {
  // With every clock known, no block is estimated; with noise sigma the
  // covariance's x0 variance must be positive and its sd within a factor 3
  // of the spread the same fit shows over 12 noise draws (an independent
  // Monte-Carlo check of the propagated uncertainty).
  const std::vector<Camera> cams = Rig();
  const std::vector<BlockObservation> exact = Observe(cams, Truth());
  std::vector<double> x0;
  double predicted_sd = 0;
  for (int draw = 0; draw < 12; ++draw) {
    pcg32 rng(4242, draw);
    std::vector<BlockObservation> obs = exact;
    for (BlockObservation& o : obs) {
      o.pixel += 1.0 * Eigen::Vector2d(StandardNormal(rng), StandardNormal(rng));
    }
    const PitchFxFitResult fit = FitPitchFx(obs, cams);
    ASSERT_TRUE(fit.ok) << fit.reason;
    EXPECT_FALSE(fit.clock_offsets[1].estimated);
    x0.push_back(fit.pitchfx.p0_m.z());
    predicted_sd = std::sqrt(fit.covariance(2, 2));
  }
  double mean = 0, var = 0;
  for (double v : x0) mean += v / x0.size();
  for (double v : x0) var += (v - mean) * (v - mean) / (x0.size() - 1);
  ASSERT_GT(predicted_sd, 0.0);
  EXPECT_GT(predicted_sd, std::sqrt(var) / 3);
  EXPECT_LT(predicted_sd, std::sqrt(var) * 3);
}

}  // namespace
}  // namespace lego
