#include "sim/people/batter_motion.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "sim/physics/pitch_launch.h"
#include "tracker/core/input_error.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

constexpr double kMph = 0.44704;  // m/s, exact
constexpr double kRho = 1.194;
constexpr uint64_t kSeed = 20240611;

// A few pitches: a 94 mph four-seamer down the middle, an 85 mph changeup low
// and away from a right-handed batter, a 79 mph curveball up and in.
std::vector<BallFlight> Pitches() {
  std::vector<BallFlight> out;
  PitchSpec ff;
  out.push_back(SimulatePitch(ff, kRho, BallFlightOptions{}));
  PitchSpec ch;
  ch.type = "CH";
  ch.release_speed_mph = 85;
  ch.spin_rpm = 1790;
  ch.spin_tilt_deg = 235;
  ch.plate_target_m = {0.15, 0.55};
  out.push_back(SimulatePitch(ch, kRho, BallFlightOptions{}));
  PitchSpec cu;
  cu.type = "CU";
  cu.release_speed_mph = 79;
  cu.spin_rpm = 2530;
  cu.spin_tilt_deg = 200;
  cu.plate_target_m = {-0.15, 0.95};
  out.push_back(SimulatePitch(cu, kRho, BallFlightOptions{}));
  return out;
}

struct Case {
  BatterSpec spec;
  int pitch = 0;
  std::unique_ptr<BatterMotion> motion;
};

// The motions every test looks at (built once: planning costs ~10 ms each).
const std::vector<Case>& Cases() {
  static const std::vector<Case>* cases = [] {
    static const std::vector<BallFlight> pitches = Pitches();
    auto* v = new std::vector<Case>;
    const PlayOutcome intents[] = {PlayOutcome::kInPlay, PlayOutcome::kFoul,
                                   PlayOutcome::kSwingMiss, PlayOutcome::kNoSwing};
    int id = 0;
    for (int rep = 0; rep < 4; ++rep) {
      for (PlayOutcome intent : intents) {
        for (int side = 0; side < 2; ++side, ++id) {
          Case c;
          c.spec.batter_id = id;
          c.spec.side = side ? BatterSide::kLeft : BatterSide::kRight;
          c.spec.height_m = 1.78 + 0.05 * ((id * 7) % 5);
          c.spec.intent = intent;
          c.pitch = id % 3;
          v->push_back(std::move(c));
        }
      }
    }
    // Timing errors: contact is whatever happens in 3D.
    for (double e : {-0.012, -0.004, 0.003, 0.008, 0.02, -0.03}) {
      Case c;
      c.spec.batter_id = id++;
      c.spec.side = id % 2 ? BatterSide::kLeft : BatterSide::kRight;
      c.spec.intent = PlayOutcome::kInPlay;
      c.spec.timing_error_s = e;
      c.pitch = id % 3;
      v->push_back(std::move(c));
    }
    for (Case& c : *v) {
      const BallFlight& p = pitches[c.pitch];
      c.motion = std::make_unique<BatterMotion>(c.spec, p, p.StartTime(), kSeed);
    }
    return v;
  }();
  return *cases;
}

std::string Name(const Case& c) {
  return "batter " + std::to_string(c.spec.batter_id) + " intent " +
         std::to_string(static_cast<int>(c.spec.intent)) + " pitch " + std::to_string(c.pitch) +
         " timing " + std::to_string(c.spec.timing_error_s);
}

bool IntendsContact(const Case& c) {
  return c.spec.timing_error_s == 0 &&
         (c.spec.intent == PlayOutcome::kInPlay || c.spec.intent == PlayOutcome::kFoul);
}

// Velocity of the bat point `from_tip_m` from the head, own central difference.
Eigen::Vector3d HeadVelocity(const BatterMotion& m, double t, double from_tip_m) {
  const double s = 1 - from_tip_m / BatState::kLengthM;
  constexpr double h = 1e-5;
  return (m.BatAt(t + h).PointAt(s) - m.BatAt(t - h).PointAt(s)) / (2 * h);
}

// Independent brute force over the whole pitch: the smallest gap between the
// ball and the bat (own projection onto the axis) and the first time it is
// negative (or -1).
double BruteMinGap(const BatterMotion& m, double* first_negative) {
  const BallFlight& pitch = m.pitch();
  const double r_ball = pitch.options().ball_radius_m;
  double best = 1e9;
  *first_negative = -1;
  for (double t = pitch.StartTime(); t <= pitch.EndTime(); t += 1e-5) {
    const Eigen::Vector3d ball = pitch.PositionAt(t);
    if (ball.y() > 3.0) continue;  // far from any bat
    const BatState b = m.BatAt(t);
    const Eigen::Vector3d a = b.tip_m - b.knob_m;
    const double s = std::clamp((ball - b.knob_m).dot(a) / a.dot(a), 0.0, 1.0);
    const double gap = (ball - (b.knob_m + s * a)).norm() - r_ball - b.RadiusAt(s);
    if (gap < 0 && *first_negative < 0) *first_negative = t;
    best = std::min(best, gap);
  }
  return best;
}

TEST(BatterSpec, CheckNamesTheField) {
  BatterSpec s;
  EXPECT_NO_THROW(s.Check());
  auto expect_field = [](BatterSpec bad, const std::string& field) {
    try {
      bad.Check();
      ADD_FAILURE() << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("BatterSpec." + field), std::string::npos) << e.what();
    }
  };
  BatterSpec bad = s;
  bad.batter_id = -1;
  expect_field(bad, "batter_id");
  bad = s;
  bad.height_m = 3;
  expect_field(bad, "height_m");
  bad = s;
  bad.timing_error_s = std::nan("");
  expect_field(bad, "timing_error_s");
  const BallFlight pitch = SimulatePitch(PitchSpec{}, kRho, BallFlightOptions{});
  EXPECT_THROW(BatterMotion(bad, pitch, 0.3, 1), InputError);
}

TEST(BatterStyle, KeyedBySeedAndBatter) {
  const BatterStyle a = DrawBatterStyle(7, 3, 1.85), b = DrawBatterStyle(7, 3, 1.85);
  EXPECT_EQ(a.bat_speed_mph, b.bat_speed_mph);
  EXPECT_EQ(a.stance_width_m, b.stance_width_m);
  EXPECT_NE(DrawBatterStyle(7, 4, 1.85).bat_speed_mph, a.bat_speed_mph);
  EXPECT_NE(DrawBatterStyle(8, 3, 1.85).bat_speed_mph, a.bat_speed_mph);
  for (int id = 0; id < 500; ++id) {
    const BatterStyle s = DrawBatterStyle(kSeed, id, 1.85);
    EXPECT_GE(s.bat_speed_mph, 60);
    EXPECT_LE(s.bat_speed_mph, 80);
    EXPECT_GE(s.swing_duration_s, 0.12);
    EXPECT_LE(s.swing_duration_s, 0.18);
  }
}

// Over the on-time swings (a large timing error can meet the ball anywhere in
// the swing, e.g. 30 ms early in the rising, slowing follow-through).
TEST(BatterMotion, SwingSpeedDurationAndAttackAngle) {
  int measured = 0;
  for (const Case& c : Cases()) {
    const BatterMotion& m = *c.motion;
    if (!m.ContactTime() || c.spec.timing_error_s != 0) continue;
    ASSERT_TRUE(m.SwingStartTime()) << Name(c);
    const double t = *m.ContactTime();
    // Bat speed 6 in from the head (Statcast's point) at contact.
    const Eigen::Vector3d v = HeadVelocity(m, t, 6 * 0.0254);
    EXPECT_GE(v.norm() / kMph, 60) << Name(c);
    EXPECT_LE(v.norm() / kMph, 80) << Name(c);
    const double duration = t - *m.SwingStartTime();
    EXPECT_GE(duration, 0.12) << Name(c);
    EXPECT_LE(duration, 0.18) << Name(c);
    const Eigen::Vector3d v_head = HeadVelocity(m, t, 0.0);
    const double attack = std::atan2(v_head.z(), std::hypot(v_head.x(), v_head.y())) * 180 / kPi;
    EXPECT_GE(attack, -10) << Name(c);
    EXPECT_LE(attack, 30) << Name(c);
    ++measured;
  }
  EXPECT_GE(measured, 16);
}

TEST(BatterMotion, ContactIffBallAndBatMeetInThreeD) {
  for (const Case& c : Cases()) {
    const BatterMotion& m = *c.motion;
    double first = -1;
    const double min_gap = BruteMinGap(m, &first);
    EXPECT_EQ(m.ContactTime().has_value(), min_gap < 0) << Name(c) << " min gap " << min_gap;
    if (IntendsContact(c)) {
      EXPECT_LT(min_gap, 0) << Name(c);
      EXPECT_TRUE(m.ContactTime()) << Name(c);
    }
    if (c.spec.intent == PlayOutcome::kSwingMiss) {
      EXPECT_GT(min_gap, 0.04) << Name(c);
      EXPECT_FALSE(m.ContactTime()) << Name(c);
      EXPECT_EQ(m.Outcome(), PlayOutcome::kSwingMiss) << Name(c);
    }
    if (c.spec.intent == PlayOutcome::kNoSwing) {
      EXPECT_FALSE(m.SwingStartTime()) << Name(c);
      EXPECT_EQ(m.Outcome(), PlayOutcome::kNoSwing) << Name(c);
    }
    if (m.ContactTime() && first >= 0) {
      EXPECT_NEAR(*m.ContactTime(), first, 2e-5) << Name(c);
    }
  }
}

TEST(BatterMotion, OutcomeFollowsTheContact) {
  for (const Case& c : Cases()) {
    const BatterMotion& m = *c.motion;
    if (!m.ContactTime()) {
      EXPECT_TRUE(m.Outcome() == PlayOutcome::kNoSwing || m.Outcome() == PlayOutcome::kSwingMiss);
      EXPECT_FALSE(m.batted_ball());
      continue;
    }
    ASSERT_TRUE(m.batted_ball());
    const Eigen::Vector3d v = m.batted_ball()->exit.velocity_m_s;
    const double spray = std::atan2(v.x(), v.y()) * 180 / kPi;
    EXPECT_EQ(m.Outcome(), std::abs(spray) <= 45 ? PlayOutcome::kInPlay : PlayOutcome::kFoul)
        << Name(c);
    // With no timing error the intent is met.
    if (IntendsContact(c)) {
      EXPECT_EQ(m.Outcome(), c.spec.intent) << Name(c);
    }
  }
}

TEST(BatterMotion, EventsInOrder) {
  for (const Case& c : Cases()) {
    const BatterMotion& m = *c.motion;
    std::vector<double> order;
    for (const std::optional<double>& e : {m.LegLiftTime(), m.FootDownTime(), m.SwingStartTime(),
                                           m.ContactTime(), m.FirstStepTime()}) {
      if (e) order.push_back(*e);
    }
    ASSERT_TRUE(m.LegLiftTime() && m.FootDownTime()) << Name(c);
    for (size_t i = 1; i < order.size(); ++i) EXPECT_LT(order[i - 1], order[i]) << Name(c);
    EXPECT_EQ(m.FirstStepTime().has_value(), m.Outcome() == PlayOutcome::kInPlay) << Name(c);
    // The load is around the pitcher's release; the contact before the ball
    // passes the plate's rear point.
    EXPECT_NEAR(*m.LegLiftTime(), m.pitch().StartTime(), 0.25) << Name(c);
    if (m.ContactTime()) {
      EXPECT_LT(*m.ContactTime(), *m.pitch().TimeAtY(0.0)) << Name(c);
    }
  }
}

TEST(BatterMotion, BodyStaysRigidHandsOnBatFeetPlanted) {
  for (const Case& c : Cases()) {
    const BatterMotion& m = *c.motion;
    const BodyProportions& body = m.proportions();
    const double ankle_z = body.AnkleHeight();
    const bool left_handed = c.spec.side == BatterSide::kLeft;
    const int front_ankle = CocoIndex(left_handed ? CocoJoint::kRightAnkle : CocoJoint::kLeftAnkle);
    const int rear_ankle = CocoIndex(left_handed ? CocoJoint::kLeftAnkle : CocoJoint::kRightAnkle);
    const int bottom_wrist =
        CocoIndex(left_handed ? CocoJoint::kRightWrist : CocoJoint::kLeftWrist);
    const int top_wrist = CocoIndex(left_handed ? CocoJoint::kLeftWrist : CocoJoint::kRightWrist);
    const double lift_begin = *m.LegLiftTime() - m.style().lift_duration_s;
    const double t_end = m.pitch().StartTime() + 4.0;
    const double run_start = m.FirstStepTime().value_or(1e9);
    const double hold_end = m.BatReleaseTime().value_or(1e9);
    const double swing_begin = m.SwingStartTime().value_or(1e9);
    const Pose3d first = m.PoseAt(0);
    const std::pair<CocoJoint, CocoJoint> bones[] = {
        {CocoJoint::kLeftShoulder, CocoJoint::kLeftElbow},
        {CocoJoint::kLeftElbow, CocoJoint::kLeftWrist},
        {CocoJoint::kRightShoulder, CocoJoint::kRightElbow},
        {CocoJoint::kRightElbow, CocoJoint::kRightWrist},
        {CocoJoint::kLeftHip, CocoJoint::kLeftKnee},
        {CocoJoint::kLeftKnee, CocoJoint::kLeftAnkle},
        {CocoJoint::kRightHip, CocoJoint::kRightKnee},
        {CocoJoint::kRightKnee, CocoJoint::kRightAnkle},
        {CocoJoint::kLeftHip, CocoJoint::kRightHip},
        {CocoJoint::kLeftShoulder, CocoJoint::kRightShoulder},
        {CocoJoint::kNeck, CocoJoint::kNose}};
    constexpr double dt = 1e-3;
    Pose3d prev = first;
    double worst_speed = 0, worst_bone = 0, worst_grip = 0, worst_plant = 0;
    for (double t = dt; t < t_end; t += dt) {
      const Pose3d p = m.PoseAt(t);
      for (const auto& [a, b] : bones) {
        worst_bone =
            std::max(worst_bone, std::abs((p[CocoIndex(a)] - p[CocoIndex(b)]).norm() -
                                          (first[CocoIndex(a)] - first[CocoIndex(b)]).norm()));
      }
      const bool swinging = t >= swing_begin - 0.01 && t <= hold_end + 0.3;
      for (int q = 0; q < kNumCocoJoints; ++q) {
        if (swinging && (q == bottom_wrist || q == top_wrist)) continue;
        worst_speed = std::max(worst_speed, (p[q] - prev[q]).norm() / dt);
      }
      if (t < hold_end) {
        const BatState bat = m.BatAt(t);
        worst_grip = std::max(worst_grip, (p[bottom_wrist] - bat.PointAt(0.035 / 0.8636)).norm());
        worst_grip = std::max(worst_grip, (p[top_wrist] - bat.PointAt(0.13 / 0.8636)).norm());
      }
      // Planted: the rear foot until the first step, the front foot before
      // the leg lift and from foot down to the first step.
      if (t < run_start) {
        worst_plant = std::max(worst_plant, (p[rear_ankle] - first[rear_ankle]).norm());
        worst_plant = std::max(worst_plant, std::abs(p[rear_ankle].z() - ankle_z));
        if (t < lift_begin) {
          worst_plant = std::max(worst_plant, (p[front_ankle] - first[front_ankle]).norm());
        }
        if (t > *m.FootDownTime()) {
          const Pose3d down = m.PoseAt(*m.FootDownTime());
          worst_plant = std::max(worst_plant, (p[front_ankle] - down[front_ankle]).norm());
          worst_plant = std::max(worst_plant, std::abs(p[front_ankle].z() - ankle_z));
        }
      }
      prev = p;
    }
    EXPECT_LT(worst_bone, 1e-9) << Name(c);
    EXPECT_LT(worst_speed, 40) << Name(c);
    EXPECT_LT(worst_grip, 1e-6) << Name(c);
    EXPECT_LT(worst_plant, 1e-9) << Name(c);
  }
}

TEST(BatterMotion, StandsInTheBoxOnHisSide) {
  for (const Case& c : Cases()) {
    const BatterMotion& m = *c.motion;
    const Pose3d p = m.PoseAt(m.pitch().StartTime());
    const double sign = c.spec.side == BatterSide::kRight ? -1 : 1;
    for (CocoJoint a : {CocoJoint::kLeftAnkle, CocoJoint::kRightAnkle}) {
      // Batter's box: 4 ft wide from 6 in off the plate's side (17 in wide).
      const double x = sign * p[CocoIndex(a)].x();
      EXPECT_GT(x, 8.5 * 0.0254 + 6 * 0.0254) << Name(c);
      EXPECT_LT(x, 8.5 * 0.0254 + 6 * 0.0254 + 4 * 0.3048) << Name(c);
      EXPECT_LT(std::abs(p[CocoIndex(a)].y() - 8.5 * 0.0254), 3 * 0.3048) << Name(c);
    }
  }
}

TEST(BatterMotion, RunsToFirstAfterABallInPlayElseStays) {
  const Eigen::Vector2d first_base(19.39, 19.39);
  int runs = 0;
  for (const Case& c : Cases()) {
    const BatterMotion& m = *c.motion;
    auto pelvis = [&](double t) {
      const Pose3d p = m.PoseAt(t);
      const Eigen::Vector3d mid =
          0.5 * (p[CocoIndex(CocoJoint::kLeftHip)] + p[CocoIndex(CocoJoint::kRightHip)]);
      return Eigen::Vector2d(mid.x(), mid.y());
    };
    if (m.Outcome() == PlayOutcome::kInPlay) {
      ++runs;
      const double t0 = *m.FirstStepTime();
      const Eigen::Vector2d start = pelvis(t0), later = pelvis(t0 + 2.0);
      const Eigen::Vector2d d = later - start;
      EXPECT_GT(d.x(), 0) << Name(c);
      EXPECT_GT(d.y(), 0) << Name(c);
      EXPECT_GT(d.norm(), 6) << Name(c);
      EXPECT_GT(d.normalized().dot((first_base - start).normalized()), std::cos(15 * kPi / 180))
          << Name(c);
      // The first step is the first motion toward first: the pelvis is still
      // just before it and moves toward first just after.
      EXPECT_LT((pelvis(t0 - 0.01) - start).norm(), 1e-3) << Name(c);
      EXPECT_GT((pelvis(t0 + 0.3) - start).dot(first_base - start), 0) << Name(c);
      // The bat was let go and lies on the ground.
      const BatState bat = m.BatAt(*m.BatReleaseTime() + 3.0);
      EXPECT_NEAR(bat.knob_m.z(), BatState::kKnobRadiusM, 1e-6) << Name(c);
      EXPECT_NEAR(bat.tip_m.z(), BatState::kBarrelRadiusM, 1e-6) << Name(c);
    } else {
      EXPECT_FALSE(m.FirstStepTime());
      EXPECT_FALSE(m.BatReleaseTime());
      const double t_down = *m.FootDownTime();
      EXPECT_LT((pelvis(t_down + 2.5) - pelvis(t_down)).norm(), 0.35) << Name(c);
    }
  }
  EXPECT_GE(runs, 6);
}

TEST(BatterMotion, BatRigidThroughoutAndBallContinuesFromContact) {
  for (const Case& c : Cases()) {
    const BatterMotion& m = *c.motion;
    for (double t = 0; t < m.pitch().StartTime() + 5; t += 2e-3) {
      const BatState b = m.BatAt(t);
      ASSERT_NEAR((b.tip_m - b.knob_m).norm(), BatState::kLengthM, 1e-9) << Name(c) << " " << t;
      ASSERT_GE(std::min(b.knob_m.z(), b.tip_m.z()), 0.0) << Name(c) << " " << t;
    }
    const double t_contact = m.ContactTime().value_or(1e9);
    for (double t = m.pitch().StartTime(); t < m.pitch().StartTime() + 3; t += 0.01) {
      if (t < t_contact) {
        EXPECT_EQ(m.BallPositionAt(t), m.pitch().PositionAt(t)) << Name(c);
      } else {
        EXPECT_EQ(m.BallPositionAt(t), m.batted_ball()->flight.PositionAt(t)) << Name(c);
      }
    }
    if (m.batted_ball()) {
      // The batted ball leaves from where the pitch was at contact.
      EXPECT_LT(
          (m.batted_ball()->flight.PositionAt(t_contact) - m.pitch().PositionAt(t_contact)).norm(),
          1e-9);
    }
  }
}

TEST(BatterMotion, DeterministicAndMirrored) {
  const BallFlight pitch = SimulatePitch(PitchSpec{}, kRho, BallFlightOptions{});
  BatterSpec spec;
  spec.batter_id = 11;
  const BatterMotion a(spec, pitch, pitch.StartTime(), 5), b(spec, pitch, pitch.StartTime(), 5);
  for (double t : {0.0, 0.3, 0.55, 0.69, 0.72, 1.0, 2.0}) {
    EXPECT_EQ(a.PoseAt(t)[CocoIndex(CocoJoint::kRightWrist)],
              b.PoseAt(t)[CocoIndex(CocoJoint::kRightWrist)]);
    EXPECT_EQ(a.BatAt(t).tip_m, b.BatAt(t).tip_m);
  }
  EXPECT_EQ(a.ContactTime(), b.ContactTime());
}

// Summary numbers over many batters (also a loose check of the distributions).
TEST(BatterMotion, OutcomeStatistics) {
  const BallFlight pitch = SimulatePitch(PitchSpec{}, kRho, BallFlightOptions{});
  double ev_sum = 0, la_sum = 0, la_min = 90, la_max = -90, ev_min = 200, ev_max = 0;
  int n = 0, fair = 0;
  for (int id = 100; id < 124; ++id) {
    BatterSpec spec;
    spec.batter_id = id;
    spec.side = id % 2 ? BatterSide::kLeft : BatterSide::kRight;
    const BatterMotion m(spec, pitch, pitch.StartTime(), kSeed);
    ASSERT_TRUE(m.batted_ball());
    const BatBallExit& e = m.batted_ball()->exit;
    ev_sum += e.exit_speed_mph;
    la_sum += e.launch_angle_deg;
    la_min = std::min(la_min, e.launch_angle_deg);
    la_max = std::max(la_max, e.launch_angle_deg);
    ev_min = std::min(ev_min, e.exit_speed_mph);
    ev_max = std::max(ev_max, e.exit_speed_mph);
    fair += e.fair;
    ++n;
  }
  std::printf(
      "in-play intents: %d/%d fair, exit %.1f mph (%.1f-%.1f), launch %.1f deg (%.1f-%.1f)\n", fair,
      n, ev_sum / n, ev_min, ev_max, la_sum / n, la_min, la_max);
  EXPECT_EQ(fair, n);
  EXPECT_GT(ev_sum / n, 85);
  EXPECT_LT(ev_sum / n, 110);
  EXPECT_LT(la_min, 5);
  EXPECT_GT(la_max, 25);
}

}  // namespace
}  // namespace lego
