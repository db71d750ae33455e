#include "tracker/fit3d/nathan_fit.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tracker/core/input_error.h"
#include "tracker/core/random_streams.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

constexpr double kRpmToRadPerS = 2 * kPi / 60;

// REFERENCE's sanity numbers for the model: pure backspin, 90 mph, 2200 rpm,
// released level at y = 54 ft, z = 5.8 ft: 0.419 s to the front of the plate,
// 81.7 mph there, about 20 in of Magnus rise against the spinless pitch.
TEST(NathanModel, ReproducesTheReferenceSanityNumbers) {
  NathanFitOptions o;
  o.time_step_s = 1e-4;
  const double v0 = 90 / MpsToMph(1.0);
  const double p0[3] = {0, 54 * kMetersPerFoot, 5.8 * kMetersPerFoot};
  const double v[3] = {0, -v0, 0};
  // Backspin for a ball moving along -y: omega along -x (omega x v points up).
  const double backspin[3] = {-2200 * kRpmToRadPerS, 0, 0};
  const double none[3] = {0, 0, 0};
  auto at_plate = [&](const double* omega, double* t_out, double* p_out, double* v_out) {
    double lo = 0.3, hi = 0.6;  // bisection on y(t) = 17 in
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      double p[3], vv[3];
      NathanStateAt(p0, v, omega, mid, o, p, vv);
      (p[1] > kPitchFxPlateY ? lo : hi) = mid;
    }
    *t_out = lo;
    NathanStateAt(p0, v, omega, lo, o, p_out, v_out);
  };
  double t, p[3], vel[3], t_none, p_none[3], v_none[3];
  at_plate(backspin, &t, p, vel);
  at_plate(none, &t_none, p_none, v_none);
  EXPECT_NEAR(t, 0.419, 0.004);
  EXPECT_NEAR(MpsToMph(std::sqrt(vel[0] * vel[0] + vel[1] * vel[1] + vel[2] * vel[2])), 81.7, 0.5);
  EXPECT_NEAR(MetersToInches(p[2] - p_none[2]), 20, 2);
  EXPECT_NEAR(p[0], 0.0, 1e-12);  // pure backspin: no sideways force
}

TEST(NathanModel, LiftIsPerpendicularToTheVelocityAndVanishesWithoutSpin) {
  NathanFitOptions o;
  const double v[3] = {1.2, -38.0, -2.1};
  const double omega[3] = {-150.0, 20.0, 90.0};
  double a[3];
  NathanAcceleration(v, omega, o, a);
  double a_none[3];
  const double none[3] = {0, 0, 0};
  NathanAcceleration(v, none, o, a_none);
  // a - a_none is the lift plus the spin's extra drag (along v): its part
  // across v must be perpendicular to omega too (omega x v is).
  Eigen::Vector3d lift(a[0] - a_none[0], a[1] - a_none[1], a[2] - a_none[2]);
  const Eigen::Vector3d vv(v[0], v[1], v[2]);
  lift -= lift.dot(vv.normalized()) * vv.normalized();
  EXPECT_NEAR(lift.dot(Eigen::Vector3d(omega[0], omega[1], omega[2])), 0.0, 1e-9);
  EXPECT_GT(lift.norm(), 1.0);
  // Without spin: drag along -v and gravity only.
  Eigen::Vector3d drag(a_none[0], a_none[1], a_none[2] + kStandardGravity);
  EXPECT_NEAR(drag.normalized().dot(-vv.normalized()), 1.0, 1e-12);
}

// The lift direction of Statcast spin axis `axis_deg`, worked by hand from its
// definition: the clock angle theta = axis - 180 degrees runs from up (0)
// toward the pitcher's right, which is world -x (he faces -y).
Eigen::Vector3d LiftDirection(double axis_deg) {
  const double theta = (axis_deg - 180) * kPi / 180;
  return {-std::sin(theta), 0.0, std::cos(theta)};
}

// Two blocks like PITCHf/x's, 1920x1080 at 120 fps.
std::vector<Camera> Rig() {
  Camera home = Camera::LookAt("home", {0.6, -15.0, 8.0}, {0.0, 7.0, 0.8}, 1920, 1080, 30.0);
  Camera first = Camera::LookAt("first", {20.0, 4.0, 9.0}, {0.0, 9.0, 1.2}, 1920, 1080, 50.0);
  for (Camera* c : {&home, &first}) {
    c->fps = 120;
    c->shutter_s = 0.002;
  }
  return {home, first};
}

// Pixels of a Nathan flight released at t = 0 (y = 54 ft) until the plate,
// with Gaussian pixel noise; and the nine-parameter fit of them as the start.
struct Flight {
  std::vector<BlockObservation> observations;
  PitchFx9 start;
};

Flight Observe(const std::vector<Camera>& cams, const Eigen::Vector3d& v0,
               const Eigen::Vector3d& omega, double noise_px, uint64_t seed) {
  NathanFitOptions o;
  const Eigen::Vector3d p0(-0.5, 54 * kMetersPerFoot, 1.8);
  Flight f;
  pcg32 rng(seed, 3);
  for (size_t b = 0; b < cams.size(); ++b) {
    for (int i = 0; i < 60; ++i) {
      const double t = cams[b].FrameMidTime(i);
      double p[3], v[3];
      NathanStateAt(p0.data(), v0.data(), omega.data(), t, o, p, v);
      if (p[1] < kPitchFxPlateY) break;
      const auto px = cams[b].ProjectToPixel(Eigen::Vector3d(p[0], p[1], p[2]));
      EXPECT_TRUE(px && cams[b].InImage(*px));
      const Eigen::Vector2d noise(StandardNormal(rng), StandardNormal(rng));
      f.observations.push_back({static_cast<int>(b), t, *px + noise_px * noise});
    }
  }
  const PitchFxFitResult nine = FitPitchFx(f.observations, cams);
  EXPECT_TRUE(nine.ok) << nine.reason;
  f.start = nine.pitchfx;
  return f;
}

TEST(NathanFit, RecoversTheTransverseSpinOfExactTracks) {
  // A right-hander's four-seamer: 2300 rpm of pure transverse spin whose
  // lift points up and toward his arm side (-x), tilt 1:00 = 210 degrees.
  const std::vector<Camera> cams = Rig();
  const Eigen::Vector3d v0(1.0, -41.0, -1.0);
  const Eigen::Vector3d m = LiftDirection(210);
  const Eigen::Vector3d m_perp = (m - m.dot(v0.normalized()) * v0.normalized()).normalized();
  const Eigen::Vector3d omega = 2300 * kRpmToRadPerS * v0.normalized().cross(m_perp);
  const Flight f = Observe(cams, v0, omega, 0.0, 1);
  const NathanFitResult fit = FitNathan(f.observations, cams, f.start);
  ASSERT_TRUE(fit.ok) << fit.reason;
  EXPECT_NEAR(fit.spin_rate_transverse_rpm, 2300, 2300 * 0.002);
  EXPECT_NEAR(fit.spin_axis_deg, 210, 0.3);
  for (double rms : fit.rms_px) EXPECT_LT(rms, 0.01);
}

TEST(NathanFit, GyroSpinIsSplitAgainstTheVelocityAtTheFirstObservation) {
  // A four-seamer with as much gyro spin as transverse spin (1500 rpm each,
  // along and across the release velocity). The flight's velocity turns
  // by degrees before the first observation, which moves gyro spin across:
  // the reported split is the true spin split against the true velocity
  // there (worked here from the exact flight), to 1 %.
  const std::vector<Camera> cams = Rig();
  const Eigen::Vector3d v0(1.0, -41.0, -1.0);
  const Eigen::Vector3d m = LiftDirection(210);
  const Eigen::Vector3d m_perp = (m - m.dot(v0.normalized()) * v0.normalized()).normalized();
  const Eigen::Vector3d omega =
      1500 * kRpmToRadPerS * (v0.normalized().cross(m_perp) + v0.normalized());
  const Flight f = Observe(cams, v0, omega, 0.0, 1);
  NathanFitOptions o;
  const NathanFitResult fit = FitNathan(f.observations, cams, f.start, o);
  ASSERT_TRUE(fit.ok) << fit.reason;
  double first = 1e9;
  for (const BlockObservation& ob : f.observations) first = std::min(first, ob.time_s);
  const Eigen::Vector3d p0(-0.5, 54 * kMetersPerFoot, 1.8);
  Eigen::Vector3d p, v;
  NathanStateAt(p0.data(), v0.data(), omega.data(), first, o, p.data(), v.data());
  const Eigen::Vector3d v_hat = v.normalized();
  const double transverse = (omega - omega.dot(v_hat) * v_hat).norm() / kRpmToRadPerS;
  const double gyro = std::abs(omega.dot(v_hat)) / kRpmToRadPerS;
  EXPECT_NEAR(fit.spin_rate_transverse_rpm, transverse, 0.01 * transverse);
  EXPECT_NEAR(fit.spin_rate_gyro_rpm, gyro, 0.01 * gyro);
}

TEST(NathanFit, NoiseGivesAnHonestUncertainty) {
  // A left-hander's curveball: 2500 rpm of topspin tilted to his glove side
  // (-x; his arm is on the first-base side), lift down and toward -x, axis
  // 330 degrees. With 0.5 px noise the fit must land within three of its own
  // standard deviations of the truth, and those must be small.
  const std::vector<Camera> cams = Rig();
  const Eigen::Vector3d v0(-0.5, -35.0, 1.5);
  const Eigen::Vector3d m = LiftDirection(330);
  const Eigen::Vector3d m_perp = (m - m.dot(v0.normalized()) * v0.normalized()).normalized();
  const Eigen::Vector3d omega = 2500 * kRpmToRadPerS * v0.normalized().cross(m_perp);
  const Flight f = Observe(cams, v0, omega, 0.5, 17);
  const NathanFitResult fit = FitNathan(f.observations, cams, f.start);
  ASSERT_TRUE(fit.ok) << fit.reason;
  ASSERT_GT(fit.spin_rate_transverse_sd_rpm, 0.0);
  ASSERT_GT(fit.spin_axis_sd_deg, 0.0);
  EXPECT_LT(std::abs(fit.spin_rate_transverse_rpm - 2500), 3 * fit.spin_rate_transverse_sd_rpm + 1);
  EXPECT_LT(std::abs(fit.spin_axis_deg - 330), 3 * fit.spin_axis_sd_deg + 0.1);
  EXPECT_LT(fit.spin_rate_transverse_sd_rpm, 150);
  EXPECT_LT(fit.spin_axis_sd_deg, 5);
}

TEST(NathanFit, RefusesBadOptionsAndTooFewObservations) {
  NathanFitOptions o;
  o.air_density_kg_m3 = 0;
  EXPECT_THROW(o.Check(), InputError);
  o = NathanFitOptions();
  o.time_step_s = 0.2;
  EXPECT_THROW(o.Check(), InputError);
  const std::vector<Camera> cams = Rig();
  PitchFx9 start;
  start.v0_m_s = {0, -40, 0};
  const NathanFitResult few = FitNathan({{0, 0.0, {1, 1}}, {1, 0.01, {2, 2}}}, cams, start);
  EXPECT_FALSE(few.ok);
  EXPECT_NE(few.reason.find("at least 8"), std::string::npos);
  EXPECT_THROW(FitNathan({{5, 0.0, {1, 1}}}, cams, start), InputError);
}

}  // namespace
}  // namespace lego
