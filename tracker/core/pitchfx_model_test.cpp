#include "tracker/core/pitchfx_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tracker/core/input_error.h"
#include "tracker/core/random_streams.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

// A typical fastball in SI: 40 m/s (89.5 mph) at 50 ft, drag and lift.
PitchFx9 Fastball() {
  PitchFx9 f;
  f.t0_s = 1.25;
  f.p0_m = {-0.3, kPitchFxY0, 1.8};
  f.v0_m_s = {1.2, -40.0, -1.5};
  f.a_m_s2 = {-3.0, 8.5, -5.0};
  return f;
}

TEST(Units, ExactDefinitions) {
  EXPECT_DOUBLE_EQ(MphToMps(1.0), 0.44704);  // 1 mph = 1609.344 m / 3600 s
  EXPECT_DOUBLE_EQ(MpsToMph(0.44704), 1.0);
  EXPECT_DOUBLE_EQ(kMetersPerFoot, 12 * kMetersPerInch);
  EXPECT_DOUBLE_EQ(kPitchFxY0, 15.24);
  EXPECT_DOUBLE_EQ(kPitchFxPlateY, 0.4318);  // DESIGN.md: front edge of the plate
  EXPECT_NEAR(kStandardGravity / kMetersPerFoot, 32.174, 1e-3);
  EXPECT_DOUBLE_EQ(MetersToInches(FeetToMeters(1.0)), 12.0);
}

TEST(PitchFxModel, PositionAndVelocityArePolynomial) {
  const PitchFx9 f = Fastball();
  EXPECT_EQ(f.PositionAt(f.t0_s), f.p0_m);
  EXPECT_EQ(f.VelocityAt(f.t0_s), f.v0_m_s);
  const double tau = 0.2;
  // Hand-expanded: x = -0.3 + 1.2*0.2 - 1.5*0.04, y = 15.24 - 8 + 4.25*0.04, z = 1.8 - 0.3
  // - 2.5*0.04.
  const Eigen::Vector3d p = f.PositionAt(f.t0_s + tau);
  EXPECT_NEAR(p.x(), -0.3 + 0.24 - 0.06, 1e-12);
  EXPECT_NEAR(p.y(), 15.24 - 8.0 + 0.17, 1e-12);
  EXPECT_NEAR(p.z(), 1.8 - 0.3 - 0.1, 1e-12);
  const Eigen::Vector3d v = f.VelocityAt(f.t0_s + tau);
  EXPECT_NEAR(v.x(), 1.2 - 0.6, 1e-12);
  EXPECT_NEAR(v.y(), -40.0 + 1.7, 1e-12);
  EXPECT_NEAR(v.z(), -1.5 - 1.0, 1e-12);
}

TEST(PitchFxModel, TimeAtYWithoutAccelerationIsDistanceOverSpeed) {
  PitchFx9 f = Fastball();
  f.a_m_s2.setZero();
  EXPECT_NEAR(*f.TimeAtY(5.24) - f.t0_s, 10.0 / 40.0, 1e-14);
  EXPECT_NEAR(*f.TimeAtY(25.24) - f.t0_s, -10.0 / 40.0, 1e-14);
  f.v0_m_s.y() = 0;
  EXPECT_FALSE(f.TimeAtY(5.0).has_value());
}

TEST(PitchFxModel, TimeAtYPicksTheBranchThroughT0) {
  const PitchFx9 f = Fastball();
  // Quadratic formula with the '-' root for vy < 0 (y decreasing, ay > 0):
  // tau = (-vy - sqrt(vy^2 + 2 ay dy)) / ay.
  const double dy = kPitchFxPlateY - kPitchFxY0;
  const double tau = (40.0 - std::sqrt(1600.0 + 2 * 8.5 * dy)) / 8.5;
  EXPECT_NEAR(*f.TimeAtY(kPitchFxPlateY) - f.t0_s, tau, 1e-13);
  EXPECT_NEAR(f.PositionAt(*f.TimeAtY(kPitchFxPlateY)).y(), kPitchFxPlateY, 1e-12);
  // Beyond the turning point y_min = y0 - vy^2 / (2 ay) there is no answer.
  EXPECT_FALSE(f.TimeAtY(kPitchFxY0 - 1600.0 / 17.0 - 1.0).has_value());
}

TEST(PitchFxModel, EndSpeedFromWorkEnergyRelation) {
  const PitchFx9 f = Fastball();
  EXPECT_NEAR(f.StartSpeed(), std::sqrt(1.44 + 1600.0 + 2.25), 1e-12);
  // vy^2 = vy0^2 + 2 ay (y - y0); t from vy; x, z velocities linear in t.
  const double dy = kPitchFxPlateY - kPitchFxY0;
  const double vy = -std::sqrt(1600.0 + 2 * 8.5 * dy);
  const double t = (vy + 40.0) / 8.5;
  const double vx = 1.2 - 3.0 * t, vz = -1.5 - 5.0 * t;
  EXPECT_NEAR(f.EndSpeed(), std::sqrt(vx * vx + vy * vy + vz * vz), 1e-10);
  EXPECT_LT(f.EndSpeed(), f.StartSpeed());
}

TEST(PitchFxModel, PfxAndPlateCrossingWithConstantVy) {
  PitchFx9 f = Fastball();
  f.a_m_s2.y() = 0;  // flight time is then distance / speed
  const double feet = 40.0 - 17.0 / 12.0;
  const double t = feet * 0.3048 / 40.0;
  const Eigen::Vector2d pfx = f.PfxInches();
  EXPECT_NEAR(pfx.x(), 0.5 * -3.0 * t * t / 0.0254, 1e-10);
  EXPECT_NEAR(pfx.y(), 0.5 * (-5.0 + 9.80665) * t * t / 0.0254, 1e-10);
  // Zero induced movement: az = -g gives pfx_z = 0.
  f.a_m_s2.z() = -kStandardGravity;
  EXPECT_NEAR(f.PfxInches().y(), 0.0, 1e-12);
  const double tp = (kPitchFxY0 - kPitchFxPlateY) / 40.0;
  const Eigen::Vector2d plate = f.PlateCrossing();
  EXPECT_NEAR(plate.x(), -0.3 + 1.2 * tp - 1.5 * tp * tp, 1e-12);
  EXPECT_NEAR(plate.y(), 1.8 - 1.5 * tp - 0.5 * kStandardGravity * tp * tp, 1e-12);
}

TEST(PitchFxModel, NeverReachingThePlateGivesNaNAndNull) {
  PitchFx9 f = Fastball();
  f.v0_m_s.y() = +5.0;  // moving away from the plate and decelerating further away
  f.a_m_s2.y() = 1.0;
  EXPECT_TRUE(std::isnan(f.EndSpeed()));
  EXPECT_TRUE(std::isnan(f.PfxInches().x()));
  const nlohmann::json j = f.ToJson();
  EXPECT_TRUE(j.at("end_speed_mph").is_null());
  EXPECT_TRUE(j.at("px_m").is_null());
}

TEST(PitchFxModel, JsonRoundTripAndUnits) {
  const PitchFx9 f = Fastball();
  const nlohmann::json j = f.ToJson();
  for (const char* key :
       {"t0_s", "x0_m", "y0_m", "z0_m", "vx0_m_s", "vy0_m_s", "vz0_m_s", "ax_m_s2", "ay_m_s2",
        "az_m_s2", "start_speed_mph", "end_speed_mph", "pfx_x_in", "pfx_z_in", "px_m", "pz_m"}) {
    EXPECT_TRUE(j.contains(key) && j.at(key).is_number()) << key;
  }
  EXPECT_NEAR(j.at("start_speed_mph").get<double>(), std::sqrt(1.44 + 1600.0 + 2.25) / 0.44704,
              1e-9);
  const PitchFx9 back = PitchFx9::FromJson(JsonView(j, "mem"));
  EXPECT_EQ(back.t0_s, f.t0_s);
  EXPECT_EQ(back.p0_m, f.p0_m);
  EXPECT_EQ(back.v0_m_s, f.v0_m_s);
  EXPECT_EQ(back.a_m_s2, f.a_m_s2);
  nlohmann::json broken = j;
  broken.erase("vy0_m_s");
  EXPECT_THROW(PitchFx9::FromJson(JsonView(broken, "mem")), InputError);
}

TEST(PitchFxModel, ReferencedAtYKeepsTheTrajectory) {
  const PitchFx9 f = Fastball();
  const PitchFx9 g = *f.ReferencedAtY(10.0);
  EXPECT_EQ(g.p0_m.y(), 10.0);
  for (double t : {1.0, 1.3, 1.6}) {
    EXPECT_LT((g.PositionAt(t) - f.PositionAt(t)).norm(), 1e-12);
    EXPECT_LT((g.VelocityAt(t) - f.VelocityAt(t)).norm(), 1e-12);
  }
}

TEST(FitPitchFxToPositions, ExactSamplesRecoverTheParameters) {
  const PitchFx9 truth = Fastball();
  std::vector<double> times;
  std::vector<Eigen::Vector3d> positions;
  // Samples from 54 ft to the plate only (50 ft is inside; the reference is solved for).
  for (int i = 0; i < 24; ++i) {
    const double t = truth.t0_s - 0.03 + i / 60.0;
    times.push_back(t);
    positions.push_back(truth.PositionAt(t));
  }
  const PitchFx9 fit = FitPitchFxToPositions(times, positions);
  EXPECT_NEAR(fit.t0_s, truth.t0_s, 1e-10);
  EXPECT_LT((fit.p0_m - truth.p0_m).norm(), 1e-9);
  EXPECT_LT((fit.v0_m_s - truth.v0_m_s).norm(), 1e-8);
  EXPECT_LT((fit.a_m_s2 - truth.a_m_s2).norm(), 1e-7);
  EXPECT_DOUBLE_EQ(fit.p0_m.y(), kPitchFxY0);

  // Samples that never include 50 ft (40 ft to the plate): the reference is extrapolated.
  times.clear();
  positions.clear();
  const double t40 = *truth.TimeAtY(kPitchFxPfxStartY);
  for (int i = 0; i < 15; ++i) {
    times.push_back(t40 + i / 60.0);
    positions.push_back(truth.PositionAt(times.back()));
  }
  const PitchFx9 fit40 = FitPitchFxToPositions(times, positions);
  EXPECT_NEAR(fit40.t0_s, truth.t0_s, 1e-9);
  EXPECT_LT((fit40.v0_m_s - truth.v0_m_s).norm(), 1e-7);
}

TEST(FitPitchFxToPositions, NoiseAveragesOut) {
  // Mean of the fit over noise is unbiased; with 1 mm noise and 60 samples the
  // speed error is far below 0.1 m/s (sigma_v ~ sigma / (T sqrt(n)) ~ 1e-3 m/s scale).
  const PitchFx9 truth = Fastball();
  pcg32 rng(3, 1);
  std::vector<double> times;
  std::vector<Eigen::Vector3d> positions;
  for (int i = 0; i < 60; ++i) {
    times.push_back(truth.t0_s - 0.05 + i / 150.0);
    const double nx = 0.001 * StandardNormal(rng);
    const double ny = 0.001 * StandardNormal(rng);
    const double nz = 0.001 * StandardNormal(rng);
    positions.push_back(truth.PositionAt(times.back()) + Eigen::Vector3d(nx, ny, nz));
  }
  const PitchFx9 fit = FitPitchFxToPositions(times, positions);
  EXPECT_NEAR(fit.StartSpeed(), truth.StartSpeed(), 0.05);
}

TEST(FitPitchFxToPositions, RejectsBadInput) {
  const std::vector<Eigen::Vector3d> three(3, Eigen::Vector3d(0, 10, 1));
  EXPECT_THROW(FitPitchFxToPositions({0, 1}, three), InputError);
  EXPECT_THROW(FitPitchFxToPositions({0, 1}, {three[0], three[1]}), InputError);
  EXPECT_THROW(FitPitchFxToPositions({0, 1, 1}, three), InputError);
  EXPECT_THROW(FitPitchFxToPositions({0, 1, NAN}, three), InputError);
}

}  // namespace
}  // namespace lego
