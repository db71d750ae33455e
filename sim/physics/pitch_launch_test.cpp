#include "sim/physics/pitch_launch.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "tracker/core/input_error.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

constexpr double kMph = 0.44704;  // m/s, exact.
constexpr double kRho = 1.194;

void ExpectHitsTarget(const PitchSpec& spec, const BallFlightOptions& options = {}) {
  const BallFlight f = SimulatePitch(spec, kRho, options);
  EXPECT_DOUBLE_EQ(f.StartTime(), spec.release_time_s);
  EXPECT_LT((f.PositionAt(spec.release_time_s) - spec.release_m).norm(), 1e-12);
  // Speed fixed to the request.
  EXPECT_NEAR(f.VelocityAt(spec.release_time_s).norm(), spec.release_speed_mph * kMph, 1e-9);
  // Crossing of the front plane of the plate, found here by our own bisection
  // on PositionAt rather than TimeAtY.
  double lo = f.StartTime(), hi = f.EndTime();
  ASSERT_LT(f.PositionAt(hi).y(), 0.4318);
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f.PositionAt(mid).y() > 0.4318 ? lo : hi) = mid;
  }
  const Eigen::Vector3d p = f.PositionAt(0.5 * (lo + hi));
  EXPECT_NEAR(p.x(), spec.plate_target_m.x(), 1e-3) << spec.type;
  EXPECT_NEAR(p.z(), spec.plate_target_m.y(), 1e-3) << spec.type;
  // Spin: requested magnitude, gyro share along the launch direction.
  const Eigen::Vector3d v_hat = f.VelocityAt(spec.release_time_s).normalized();
  const double omega = spec.spin_rpm * 2 * kPi / 60;
  EXPECT_NEAR(f.spin_rad_s().norm(), omega, 1e-9 * omega);
  EXPECT_NEAR(f.spin_rad_s().dot(v_hat),
              omega * std::sqrt(1 - spec.spin_efficiency * spec.spin_efficiency), 1e-9 * omega);
}

TEST(PitchLaunch, HitsTargetsForSeveralPitches) {
  PitchSpec ff;  // defaults: 94 mph four-seamer down the middle.
  ExpectHitsTarget(ff);

  PitchSpec cu;
  cu.type = "CU";
  cu.release_speed_mph = 79.3;
  cu.spin_rpm = 2529;
  cu.spin_tilt_deg = 200;
  cu.spin_efficiency = 0.7;
  cu.plate_target_m = {0.2, 0.45};
  cu.release_m = {-0.6, 16.5, 1.85};
  ExpectHitsTarget(cu);

  PitchSpec sl;
  sl.type = "SL";
  sl.release_speed_mph = 85.1;
  sl.spin_rpm = 2409;
  sl.spin_tilt_deg = 100;
  sl.spin_efficiency = 0.35;
  sl.plate_target_m = {-0.25, 0.6};
  ExpectHitsTarget(sl);

  PitchSpec lob;  // slow eephus, high arc, no spin.
  lob.type = "EP";
  lob.release_speed_mph = 45;
  lob.spin_rpm = 0;
  lob.plate_target_m = {0.1, 1.0};
  ExpectHitsTarget(lob);

  BallFlightOptions vacuum;
  vacuum.drag = false;
  vacuum.magnus = false;
  ExpectHitsTarget(ff, vacuum);
}

TEST(PitchLaunch, SpinVectorConvention) {
  // Toward the catcher (−y), pure backspin: the right-hand spin axis is −x (the
  // top of the ball moves back toward the pitcher) and ω × v points up.
  const Eigen::Vector3d v(0, -40, 0);
  const double omega = 2400 * 2 * kPi / 60;
  const Eigen::Vector3d back = PitchSpinVector(v, 2400, 0, 1.0);
  EXPECT_LT((back - Eigen::Vector3d(-omega, 0, 0)).norm(), 1e-9);
  // Tilt 90: movement toward +x; tilt 180: topspin, movement down.
  EXPECT_LT(
      (PitchSpinVector(v, 2400, 90, 1.0).cross(v).normalized() - Eigen::Vector3d::UnitX()).norm(),
      1e-12);
  EXPECT_LT(
      (PitchSpinVector(v, 2400, 180, 1.0).cross(v).normalized() + Eigen::Vector3d::UnitZ()).norm(),
      1e-12);
  // Pure gyro: along the velocity.
  EXPECT_LT((PitchSpinVector(v, 2400, 37, 0.0) - omega * v.normalized()).norm(), 1e-9);
}

TEST(PitchLaunch, BackspinRisesAboveTheSpinlessAim) {
  // The solver aims a backspin fastball lower than the same pitch without spin.
  PitchSpec spin, none;
  none.spin_rpm = 0;
  const BallFlight a = SimulatePitch(spin, kRho, {});
  const BallFlight b = SimulatePitch(none, kRho, {});
  EXPECT_LT(a.VelocityAt(spin.release_time_s).z(), b.VelocityAt(none.release_time_s).z());
}

TEST(PitchLaunch, CheckNamesTheField) {
  PitchSpec s;
  s.release_speed_mph = -90;
  try {
    s.Check();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("release_speed_mph"), std::string::npos) << e.what();
  }
  s = PitchSpec{};
  s.spin_efficiency = 1.5;
  EXPECT_THROW(s.Check(), InputError);
  s = PitchSpec{};
  s.release_m.y() = 0.2;
  EXPECT_THROW(s.Check(), InputError);
}

TEST(PitchLaunch, UnreachableTargetThrows) {
  PitchSpec s;
  s.release_speed_mph = 8;  // cannot carry 16 m before landing within 3 s... or at all.
  EXPECT_THROW(SimulatePitch(s, kRho, {}), InputError);
  s = PitchSpec{};
  s.plate_target_m = {0.0, 0.01};  // below the ball's radius: on the ground.
  EXPECT_THROW(SimulatePitch(s, kRho, {}), InputError);
  BallFlightOptions o;
  o.stop_below_y_m = 1.0;
  EXPECT_THROW(SimulatePitch(PitchSpec{}, kRho, o), InputError);
}

}  // namespace
}  // namespace lego
