#include "tracker/fit3d/statcast_pitch.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/test_util.h"
#include "tracker/core/input_error.h"
#include "tracker/core/random_streams.h"

namespace lego {
namespace {

using ::lego::testing::InputErrorText;
using ::lego::testing::TempDir;
using ::testing::HasSubstr;

// The oracles' own constants, from the definitions (not from units.h).
constexpr double kFt = 0.3048;            // m per ft
constexpr double kG = 9.80665;            // m/s^2, PITCHf/x's 32.174 ft/s^2
constexpr double kMph = 3600 / 1609.344;  // mph per m/s
constexpr double kPlateY = 17 * 0.0254;   // front of the plate, m
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// A constant-acceleration pitch described by its release state, with every
// Statcast quantity worked out by hand: time to a distance y by the textbook
// quadratic formula (first root of 1/2 ay tau^2 + uy tau + (ry - y) = 0 with
// uy < 0, ay > 0).
struct HandPitch {
  double t_r = 0.2;         // release, scene time
  Eigen::Vector3d r, u, a;  // position, velocity at release; acceleration
  double Tau(double y) const {
    return (-u.y() - std::sqrt(u.y() * u.y() - 2 * a.y() * (r.y() - y))) / a.y();
  }
  Eigen::Vector3d Pos(double tau) const { return r + u * tau + 0.5 * a * tau * tau; }
  Eigen::Vector3d Vel(double tau) const { return u + a * tau; }
  double PfxFt(int axis) const {
    const double t = Tau(kPlateY) - Tau(40 * kFt);
    return 0.5 * (a(axis) + (axis == 2 ? kG : 0)) * t * t / kFt;
  }
  // The estimate the fit would report: referenced at y = 50 ft.
  PitchEstimate Estimate() const {
    const double tau = Tau(50 * kFt);
    PitchEstimate e;
    e.pitchfx.t0_s = t_r + tau;
    e.pitchfx.p0_m = Pos(tau);
    e.pitchfx.p0_m.y() = 50 * kFt;
    e.pitchfx.v0_m_s = Vel(tau);
    e.pitchfx.a_m_s2 = a;
    e.release_time_s = t_r;
    return e;
  }
};

// A right-hander's four-seamer: released on the third-base side (-x), run
// toward his arm side (ax < 0), lift (az > -g), drag (ay > 0).
HandPitch RightHandedFourSeamer() {
  HandPitch h;
  h.r = {-0.6, 16.6, 1.8};
  h.u = {1.2, -41.0, -1.4};
  h.a = {-3.0, 7.5, -kG + 7.0};
  return h;
}

HandPitch Mirrored(HandPitch h) {
  h.r.x() = -h.r.x();
  h.u.x() = -h.u.x();
  h.a.x() = -h.a.x();
  return h;
}

// The hand-worked value of every column computed from the trajectory.
void ExpectMatchesHand(const StatcastPitch& s, const HandPitch& h) {
  constexpr double kTol = 1e-9;
  EXPECT_NEAR(s.release_speed, h.u.norm() * kMph, kTol);
  EXPECT_NEAR(s.release_pos_x, h.r.x() / kFt, kTol);
  EXPECT_NEAR(s.release_pos_z, h.r.z() / kFt, kTol);
  EXPECT_NEAR(s.release_extension, 60.5 - h.r.y() / kFt, kTol);
  const Eigen::Vector3d plate = h.Pos(h.Tau(kPlateY));
  EXPECT_NEAR(s.plate_x, plate.x() / kFt, kTol);
  EXPECT_NEAR(s.plate_z, plate.z() / kFt, kTol);
  EXPECT_NEAR(s.pfx_x, h.PfxFt(0), kTol);
  EXPECT_NEAR(s.pfx_z, h.PfxFt(2), kTol);
  const Eigen::Vector3d v50 = h.Vel(h.Tau(50 * kFt)) / kFt;
  EXPECT_NEAR(s.vx0, v50.x(), kTol);
  EXPECT_NEAR(s.vy0, v50.y(), kTol);
  EXPECT_NEAR(s.vz0, v50.z(), kTol);
  EXPECT_NEAR(s.ax, h.a.x() / kFt, kTol);
  EXPECT_NEAR(s.ay, h.a.y() / kFt, kTol);
  EXPECT_NEAR(s.az, h.a.z() / kFt, kTol);
}

TEST(StatcastPitch, RightHandedFourSeamerMatchesHandWorkedConstantAcceleration) {
  const HandPitch h = RightHandedFourSeamer();
  const StatcastPitch s = StatcastFromEstimate(h.Estimate());
  ExpectMatchesHand(s, h);
  EXPECT_LT(s.release_pos_x, 0);  // arm side of a right-hander: third-base side
  EXPECT_LT(s.pfx_x, 0);          // runs toward his arm side
  EXPECT_GT(s.pfx_z, 0);          // rises vs a spinless pitch
  EXPECT_LT(s.vy0, 0);            // toward the plate
  EXPECT_GT(s.az, -32.174);
  // About a foot of rise and 6 in of run over ~0.33 s: a plausible four-seamer.
  EXPECT_GT(s.pfx_z, 0.8);
  EXPECT_LT(s.pfx_z, 1.6);
  EXPECT_NEAR(s.release_extension, 6.04, 0.01);  // released at 54.46 ft
  EXPECT_NEAR(s.release_speed, 91.8, 0.1);
}

TEST(StatcastPitch, LeftHandedMirrorFlipsTheXColumnsOnly) {
  const HandPitch h = Mirrored(RightHandedFourSeamer());
  const StatcastPitch left = StatcastFromEstimate(h.Estimate());
  const StatcastPitch right = StatcastFromEstimate(RightHandedFourSeamer().Estimate());
  ExpectMatchesHand(left, h);
  EXPECT_GT(left.release_pos_x, 0);
  EXPECT_GT(left.pfx_x, 0);
  EXPECT_NEAR(left.release_pos_x, -right.release_pos_x, 1e-12);
  EXPECT_NEAR(left.plate_x, -right.plate_x, 1e-12);
  EXPECT_NEAR(left.pfx_x, -right.pfx_x, 1e-12);
  EXPECT_NEAR(left.vx0, -right.vx0, 1e-12);
  EXPECT_NEAR(left.pfx_z, right.pfx_z, 1e-12);
  EXPECT_NEAR(left.release_speed, right.release_speed, 1e-12);
}

TEST(StatcastPitch, RightHandedSliderMovesGloveSide) {
  HandPitch h = RightHandedFourSeamer();
  h.u = {0.5, -37.0, -0.8};
  h.a = {2.5, 6.0, -kG + 1.0};  // toward +x, his glove side; little lift
  const StatcastPitch s = StatcastFromEstimate(h.Estimate());
  ExpectMatchesHand(s, h);
  EXPECT_GT(s.pfx_x, 0);
  EXPECT_LT(s.release_pos_x, 0);
}

TEST(StatcastPitch, OtherReferenceDistanceIsReexpressedAtFiftyFeet) {
  const HandPitch h = RightHandedFourSeamer();
  const double tau = h.Tau(45 * kFt);
  PitchEstimate e;
  e.pitchfx.t0_s = h.t_r + tau;
  e.pitchfx.p0_m = h.Pos(tau);
  e.pitchfx.v0_m_s = h.Vel(tau);
  e.pitchfx.a_m_s2 = h.a;
  e.release_time_s = h.t_r;
  ExpectMatchesHand(StatcastFromEstimate(e), h);
}

TEST(StatcastPitch, UnknownReleaseTimeLeavesOnlyTheReleaseColumnsEmpty) {
  const HandPitch h = RightHandedFourSeamer();
  PitchEstimate e = h.Estimate();
  e.release_time_s = kNaN;
  e.covariance(0, 0) = 1e-4;
  e.release_time_sd_s = 0.01;
  const StatcastPitch s = StatcastFromEstimate(e);
  for (double v :
       {s.release_speed, s.release_pos_x, s.release_pos_z, s.release_extension, s.release_speed_sd,
        s.release_pos_x_sd, s.release_pos_z_sd, s.release_extension_sd}) {
    EXPECT_TRUE(std::isnan(v));
  }
  EXPECT_NEAR(s.plate_x, h.Pos(h.Tau(kPlateY)).x() / kFt, 1e-9);
  EXPECT_NEAR(s.plate_x_sd, 0.01 / kFt, 1e-9);
  EXPECT_NEAR(s.vy0, h.Vel(h.Tau(50 * kFt)).y() / kFt, 1e-9);
}

TEST(StatcastPitch, RejectsNonFiniteInputNamingTheField) {
  PitchEstimate e = RightHandedFourSeamer().Estimate();
  PitchEstimate bad = e;
  bad.pitchfx.v0_m_s.y() = kNaN;
  EXPECT_THAT(InputErrorText([&] { StatcastFromEstimate(bad); }), HasSubstr("pitchfx.v0_m_s"));
  bad = e;
  bad.covariance(3, 3) = -1;
  EXPECT_THAT(InputErrorText([&] { StatcastFromEstimate(bad); }), HasSubstr("covariance"));
  bad = e;
  bad.release_time_s = std::numeric_limits<double>::infinity();
  EXPECT_THAT(InputErrorText([&] { StatcastFromEstimate(bad); }), HasSubstr("release_time_s"));
  bad = e;
  bad.release_time_sd_s = -0.001;
  EXPECT_THAT(InputErrorText([&] { StatcastFromEstimate(bad); }), HasSubstr("release_time_sd_s"));
}

TEST(StatcastSpinAxis, CardinalAndTypicalDirections) {
  const double s30 = std::sin(30 * 3.14159265358979323846 / 180), c30 = std::sqrt(3.0) / 2;
  EXPECT_NEAR(StatcastSpinAxisDeg({0, 0, 1}), 180, 1e-12);       // backspin: rises
  EXPECT_NEAR(StatcastSpinAxisDeg({0, 0, -1}), 0, 1e-12);        // topspin: drops
  EXPECT_NEAR(StatcastSpinAxisDeg({-s30, 0, c30}), 210, 1e-12);  // RHP four-seamer
  EXPECT_NEAR(StatcastSpinAxisDeg({s30, 0, c30}), 150, 1e-12);   // LHP four-seamer
  EXPECT_NEAR(StatcastSpinAxisDeg({-1, 0, 0}), 270, 1e-12);      // RHP arm side
  EXPECT_NEAR(StatcastSpinAxisDeg({1, 0, 0}), 90, 1e-12);        // RHP glove side
  // Straight down from either side of the seam at 0/360.
  for (double x : {0.0, -0.0, 1e-300, -1e-300, 1e-17, -1e-17}) {
    const double deg = StatcastSpinAxisDeg({x, 0, -1});
    EXPECT_GE(deg, 0) << x;
    EXPECT_LT(deg, 360) << x;
    EXPECT_TRUE(deg < 1e-9 || deg > 360 - 1e-9) << x << " " << deg;
  }
  EXPECT_TRUE(std::isnan(StatcastSpinAxisDeg({0, 5, 0})));
  EXPECT_TRUE(std::isnan(StatcastSpinAxisDeg({kNaN, 0, 1})));
}

TEST(StatcastSpinAxis, IgnoresLengthAndYAndStaysInRange) {
  pcg32 rng(SplitMix64(Fnv1a64("StatcastSpinAxis")), 7);
  for (int i = 0; i < 1000; ++i) {
    // Movement at angle phi from straight up toward world -x (pitcher's right).
    const double phi_deg = UniformRange(rng, -180, 180);
    const double phi = phi_deg * 3.14159265358979323846 / 180;
    const double scale = std::exp(UniformRange(rng, -5, 5));
    const Eigen::Vector3d m(-std::sin(phi) * scale, UniformRange(rng, -3, 3),
                            std::cos(phi) * scale);
    const double deg = StatcastSpinAxisDeg(m);
    ASSERT_GE(deg, 0);
    ASSERT_LT(deg, 360);
    const double expected = std::fmod(180 + phi_deg + 360, 360);
    const double diff = std::remainder(deg - expected, 360.0);
    EXPECT_NEAR(diff, 0, 1e-9) << phi_deg;
  }
}

TEST(StatcastUncertainty, TranslationInXMovesPlateAndReleaseOneToOne) {
  PitchEstimate e = RightHandedFourSeamer().Estimate();
  const double sigma = 0.02;  // m
  e.covariance(0, 0) = sigma * sigma;
  const StatcastPitch s = StatcastFromEstimate(e);
  EXPECT_NEAR(s.plate_x_sd, sigma / kFt, 1e-9);
  EXPECT_NEAR(s.release_pos_x_sd, sigma / kFt, 1e-9);
  // A sideways shift changes no speed, height, distance or movement.
  for (double sd :
       {s.release_speed_sd, s.release_pos_z_sd, s.release_extension_sd, s.plate_z_sd, s.pfx_x_sd,
        s.pfx_z_sd, s.vx0_sd, s.vy0_sd, s.vz0_sd, s.ax_sd, s.ay_sd, s.az_sd}) {
    EXPECT_NEAR(sd, 0, 1e-9);
  }
}

TEST(StatcastUncertainty, SpeedFollowsVyByHand) {
  const HandPitch h = RightHandedFourSeamer();
  PitchEstimate e = h.Estimate();
  const double sigma = 0.3;  // m/s
  e.covariance(4, 4) = sigma * sigma;
  const StatcastPitch s = StatcastFromEstimate(e);
  // t0 and the release time fixed: v at release moves with v0 1:1, so
  // d|v|/dvy = vy / |v| at the release.
  EXPECT_NEAR(s.release_speed_sd, kMph * std::abs(h.u.y()) / h.u.norm() * sigma, 1e-8);
  EXPECT_NEAR(s.vy0_sd, sigma / kFt, 1e-8);
  EXPECT_NEAR(s.ax_sd, 0, 1e-9);
}

// p0.y moved by d with t0 fixed slides the trajectory along y: the ball is at
// any distance y earlier by d / vy(y), so a quantity q taken there changes by
// -q'(t) d / vy(y): vx0 by -ax / vy(50 ft), plate_x by -vx / vy at the plate;
// the flight time T from 40 ft to the plate by -d (1 / vy(plate) - 1 / vy(40 ft))
// and pfx_x = 1/2 ax T^2 by ax T dT.
TEST(StatcastUncertainty, AlongTrackShiftMovesTheFiftyFootVelocityAndThePlateCrossing) {
  const HandPitch h = RightHandedFourSeamer();
  PitchEstimate e = h.Estimate();
  const double sigma = 0.05;  // m
  e.covariance(1, 1) = sigma * sigma;
  const StatcastPitch s = StatcastFromEstimate(e);
  const Eigen::Vector3d v50 = h.Vel(h.Tau(50 * kFt));
  const Eigen::Vector3d vp = h.Vel(h.Tau(kPlateY));
  EXPECT_NEAR(s.vx0_sd, std::abs(h.a.x() / v50.y()) * sigma / kFt, 1e-8);
  EXPECT_NEAR(s.vy0_sd, std::abs(h.a.y() / v50.y()) * sigma / kFt, 1e-8);
  EXPECT_NEAR(s.plate_x_sd, std::abs(vp.x() / vp.y()) * sigma / kFt, 1e-8);
  EXPECT_NEAR(s.plate_z_sd, std::abs(vp.z() / vp.y()) * sigma / kFt, 1e-8);
  const double t = h.Tau(kPlateY) - h.Tau(40 * kFt);
  const double dt_dd = -(1 / vp.y() - 1 / h.Vel(h.Tau(40 * kFt)).y());
  EXPECT_NEAR(s.pfx_x_sd, std::abs(h.a.x() * t * dt_dd) * sigma / kFt, 1e-8);
  EXPECT_NEAR(s.ax_sd, 0, 1e-9);
}

TEST(StatcastUncertainty, ReleaseTimeAddsToReleaseColumnsOnly) {
  const HandPitch h = RightHandedFourSeamer();
  PitchEstimate e = h.Estimate();
  const double sigma = 0.02, sigma_t = 0.004;
  e.covariance(0, 0) = sigma * sigma;
  e.release_time_sd_s = sigma_t;
  const StatcastPitch s = StatcastFromEstimate(e);
  EXPECT_NEAR(s.release_pos_x_sd, std::hypot(sigma, h.u.x() * sigma_t) / kFt, 1e-8);
  EXPECT_NEAR(s.release_pos_z_sd, std::abs(h.u.z()) * sigma_t / kFt, 1e-8);
  EXPECT_NEAR(s.release_extension_sd, std::abs(h.u.y()) * sigma_t / kFt, 1e-8);
  // d|v|/dt = v.a / |v|.
  EXPECT_NEAR(s.release_speed_sd, kMph * std::abs(h.u.dot(h.a)) / h.u.norm() * sigma_t, 1e-8);
  EXPECT_NEAR(s.plate_x_sd, sigma / kFt, 1e-9);
  EXPECT_NEAR(s.vy0_sd, 0, 1e-9);
}

TEST(StatcastUncertainty, ZeroCovarianceMeansUnknownButSpinIsCopied) {
  PitchEstimate e = RightHandedFourSeamer().Estimate();
  e.release_time_sd_s = 0.01;
  e.spin_rate_transverse_rpm = 2150;
  e.spin_rate_transverse_sd_rpm = 40;
  e.spin_axis_deg = 212;
  e.spin_axis_sd_deg = 3;
  const StatcastPitch s = StatcastFromEstimate(e);
  for (double sd : {s.release_speed_sd, s.release_pos_x_sd, s.release_pos_z_sd,
                    s.release_extension_sd, s.plate_x_sd, s.plate_z_sd, s.pfx_x_sd, s.pfx_z_sd,
                    s.vx0_sd, s.vy0_sd, s.vz0_sd, s.ax_sd, s.ay_sd, s.az_sd}) {
    EXPECT_TRUE(std::isnan(sd));
  }
  EXPECT_EQ(s.spin_rate_transverse, 2150);
  EXPECT_EQ(s.spin_rate_transverse_sd, 40);
  EXPECT_EQ(s.spin_axis, 212);
  EXPECT_EQ(s.spin_axis_sd, 3);
}

// The computed columns of one pitch, in the order of the header.
std::vector<double> Computed(const StatcastPitch& s) {
  return {s.release_speed,
          s.release_pos_x,
          s.release_pos_z,
          s.release_extension,
          s.plate_x,
          s.plate_z,
          s.pfx_x,
          s.pfx_z,
          s.vx0,
          s.vy0,
          s.vz0,
          s.ax,
          s.ay,
          s.az};
}
std::vector<double> ComputedSd(const StatcastPitch& s) {
  return {s.release_speed_sd,
          s.release_pos_x_sd,
          s.release_pos_z_sd,
          s.release_extension_sd,
          s.plate_x_sd,
          s.plate_z_sd,
          s.pfx_x_sd,
          s.pfx_z_sd,
          s.vx0_sd,
          s.vy0_sd,
          s.vz0_sd,
          s.ax_sd,
          s.ay_sd,
          s.az_sd};
}

// Linear propagation against the spread of the columns over draws of the
// parameters from the covariance (small, so the columns are near linear):
// the sample sd of 20000 draws is within ~0.5 % (one sigma) of the truth.
TEST(StatcastUncertainty, MatchesMonteCarloOnACorrelatedCovariance) {
  pcg32 rng(SplitMix64(Fnv1a64("StatcastUncertainty.MonteCarlo")), 3);
  const PitchEstimate e0 = RightHandedFourSeamer().Estimate();
  Eigen::Matrix<double, 9, 9> mix;  // C = D mix mix^T D / 9: correlated
  for (int i = 0; i < 81; ++i) mix(i) = StandardNormal(rng);
  Eigen::Matrix<double, 9, 1> scale;
  scale << 0.01, 0.01, 0.01, 0.05, 0.05, 0.05, 0.1, 0.1, 0.1;
  const Eigen::Matrix<double, 9, 9> root = scale.asDiagonal() * mix / 3.0;
  PitchEstimate e = e0;
  e.covariance = root * root.transpose();
  e.release_time_sd_s = 0.003;
  const std::vector<double> predicted = ComputedSd(StatcastFromEstimate(e));

  const int n = 20000;
  std::vector<double> sum(14, 0.0), sum2(14, 0.0);
  const std::vector<double> centre = Computed(StatcastFromEstimate(e0));
  for (int draw = 0; draw < n; ++draw) {
    Eigen::Matrix<double, 9, 1> z;
    for (int i = 0; i < 9; ++i) z(i) = StandardNormal(rng);
    const Eigen::Matrix<double, 9, 1> dq = root * z;
    PitchEstimate d = e0;  // zero covariance: values only
    d.pitchfx.p0_m += dq.segment<3>(0);
    d.pitchfx.v0_m_s += dq.segment<3>(3);
    d.pitchfx.a_m_s2 += dq.segment<3>(6);
    d.release_time_s += e.release_time_sd_s * StandardNormal(rng);
    const std::vector<double> v = Computed(StatcastFromEstimate(d));
    for (int k = 0; k < 14; ++k) {
      sum[k] += v[k] - centre[k];
      sum2[k] += (v[k] - centre[k]) * (v[k] - centre[k]);
    }
  }
  for (int k = 0; k < 14; ++k) {
    const double mean = sum[k] / n;
    const double sd = std::sqrt(sum2[k] / n - mean * mean);
    EXPECT_NEAR(sd / predicted[k], 1.0, 0.03) << "column " << k << " mc " << sd;
  }
}

TEST(StatcastJson, KeysAreTheColumnNamesAndNaNIsNull) {
  PitchEstimate e = RightHandedFourSeamer().Estimate();
  e.covariance(0, 0) = 1e-4;
  e.spin_axis_deg = 205;
  const StatcastPitch s = StatcastFromEstimate(e);
  const nlohmann::json j = StatcastPitchToJson(s);
  EXPECT_EQ(j.size(), 32u);
  EXPECT_EQ(j.at("release_speed").get<double>(), s.release_speed);
  EXPECT_EQ(j.at("plate_x_sd").get<double>(), s.plate_x_sd);
  EXPECT_EQ(j.at("spin_axis").get<double>(), 205);
  EXPECT_TRUE(j.at("spin_axis_sd").is_null());
  EXPECT_TRUE(j.at("spin_rate_transverse").is_null());
  for (const char* key : {"release_pos_x", "release_pos_z", "release_extension", "plate_z", "pfx_x",
                          "pfx_z", "vx0", "vy0", "vz0", "ax", "ay", "az"}) {
    EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_TRUE(j.contains(std::string(key) + "_sd")) << key;
  }
}

const char* const kHeader =
    "play_id,block_set,release_speed,release_pos_x,release_pos_z,release_extension,plate_x,"
    "plate_z,pfx_x,pfx_z,vx0,vy0,vz0,ax,ay,az,spin_rate_transverse,spin_axis,"
    "release_speed_sd,release_pos_x_sd,release_pos_z_sd,release_extension_sd,plate_x_sd,"
    "plate_z_sd,pfx_x_sd,pfx_z_sd,vx0_sd,vy0_sd,vz0_sd,ax_sd,ay_sd,az_sd,"
    "spin_rate_transverse_sd,spin_axis_sd";

// Every number column of a pitch in the header's order (values, then sds).
std::vector<double> AllColumns(const StatcastPitch& s) {
  std::vector<double> out = Computed(s);
  out.push_back(s.spin_rate_transverse);
  out.push_back(s.spin_axis);
  for (double sd : ComputedSd(s)) out.push_back(sd);
  out.push_back(s.spin_rate_transverse_sd);
  out.push_back(s.spin_axis_sd);
  return out;
}

std::vector<std::string> SplitCommas(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

std::vector<std::string> ReadLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Two pitches: a right-hander's with every column known (spin too, with a
// round number), a left-hander's without release time or spin.
std::vector<PitchesCsvRow> TwoRows() {
  PitchEstimate right = RightHandedFourSeamer().Estimate();
  right.covariance(0, 0) = 1e-4;
  right.covariance(4, 4) = 0.09;
  right.spin_rate_transverse_rpm = 2200;
  right.spin_rate_transverse_sd_rpm = 35.5;
  right.spin_axis_deg = 212.25;
  right.spin_axis_sd_deg = 1.0 / 3;
  PitchEstimate left = Mirrored(RightHandedFourSeamer()).Estimate();
  left.covariance(6, 6) = 0.04;
  left.release_time_s = kNaN;
  return {{"e0_0000", "home+first", StatcastFromEstimate(right)},
          {"e0_0001", "", StatcastFromEstimate(left)}};
}

TEST(StatcastCsv, HeaderNaNAndNumbersRoundTrip) {
  const TempDir dir;
  const std::string path = dir.File("pitches.csv");
  const std::vector<PitchesCsvRow> rows = TwoRows();
  WritePitchesCsv(path, rows);
  const std::vector<std::string> lines = ReadLines(path);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], kHeader);
  for (size_t r = 0; r < 2; ++r) {
    const std::vector<std::string> fields = SplitCommas(lines[r + 1]);
    ASSERT_EQ(fields.size(), 34u) << lines[r + 1];
    EXPECT_EQ(fields[0], rows[r].play_id);
    EXPECT_EQ(fields[1], rows[r].block_set);
    const std::vector<double> expected = AllColumns(rows[r].pitch);
    for (size_t k = 0; k < expected.size(); ++k) {
      const std::string& f = fields[k + 2];
      if (std::isnan(expected[k])) {
        EXPECT_EQ(f, "") << "row " << r << " column " << k;
      } else {
        ASSERT_FALSE(f.empty()) << "row " << r << " column " << k;
        EXPECT_EQ(std::stod(f), expected[k]) << "row " << r << " column " << k << " " << f;
      }
    }
  }
  const std::vector<std::string> first = SplitCommas(lines[1]);
  EXPECT_EQ(first[2 + 14], "2200.0");  // a whole number still reads as a float
  const std::vector<std::string> second = SplitCommas(lines[2]);
  EXPECT_EQ(second[2], "");             // release_speed of the pitch without release
  EXPECT_EQ(second[2 + 16], "");        // and its sd
  EXPECT_FALSE(second[2 + 4].empty());  // plate_x is known
}

TEST(StatcastCsv, QuotesTextWithCommasAndQuotes) {
  const TempDir dir;
  const std::string path = dir.File("pitches.csv");
  std::vector<PitchesCsvRow> rows = TwoRows();
  rows[0].play_id = "set \"a\", 1";
  rows[0].block_set = "home";
  WritePitchesCsv(path, rows);
  const std::vector<std::string> lines = ReadLines(path);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[1].rfind("\"set \"\"a\"\", 1\",home,", 0), 0u) << lines[1];
}

TEST(StatcastCsv, MissingFolderThrowsAndLeavesNoFile) {
  const TempDir dir;
  const std::string path = dir.File("no_such_folder/pitches.csv");
  EXPECT_THAT(InputErrorText([&] { WritePitchesCsv(path, TwoRows()); }), HasSubstr(path));
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(StatcastCsv, PandasReadsTheFile) {
  if (std::system("/usr/bin/python3 -c 'import pandas' 2>/dev/null") != 0) {
    FAIL() << "pandas is missing for /usr/bin/python3: run scripts/setup (installs "
              "python3-pandas)";
  }
  const TempDir dir;
  const std::string path = dir.File("pitches.csv");
  WritePitchesCsv(path, TwoRows());
  const std::string script =
      "import pandas; d = pandas.read_csv('" + path +
      "'); "
      "assert list(d.columns[:4]) == ['play_id', 'block_set', 'release_speed', "
      "'release_pos_x'], list(d.columns); "
      "assert len(d.columns) == 34; assert len(d) == 2; "
      "assert d['release_speed'].dtype.kind == 'f'; "
      "assert d['spin_rate_transverse'].dtype.kind == 'f'; "
      "assert d['release_speed'].isna().tolist() == [False, True]; "
      "assert abs(d['release_pos_x'][0] + 0.6 / 0.3048) < 1e-12";
  EXPECT_EQ(std::system(("/usr/bin/python3 -c \"" + script + "\"").c_str()), 0) << script;
}

}  // namespace
}  // namespace lego
