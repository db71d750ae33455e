// The acceptance checks of the play simulation over a population of plays
// sampled from the shipped default scene (every pitch type, both positions,
// both hands and sides, every batter intent): independent physical bounds
// checked on every play.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "sim/scene/mound_geometry.h"
#include "sim/scene/play.h"
#include "sim/scene/play_statistics.h"
#include "sim/scene/scene.h"
#include "sim/scene/scene_sampling.h"
#include "tests/support/coco_bones.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

constexpr int kPlays = 120;
constexpr double kDt = 2e-3;

using test::RigidCocoBones;

struct PopulationResult {
  int plays = 0;
  double worst_bone_change_m = 0;
  double worst_speed_m_s = 0;  // any joint except the exempt wrists
  std::string worst_speed_where;
  // Closest approach of a batter's wrist to its own shoulder during the swing
  // (height-scaled to a 1.85 m batter): where a hand passes by its shoulder
  // the elbow has to whip around it, so this is what the speed bound stresses.
  double closest_wrist_to_shoulder_m = 1e9;
  std::string closest_wrist_where;
  double worst_foot_below_ground_m = 0;  // ankle below its sole height over the surface
  int contacts = 0;
  double worst_contact_excess_m = -1;  // bat-ball gap minus the radii, at contact
  double worst_release_speed_diff_mph = 0;
  double worst_release_jump_m = 0;
  std::vector<double> windup_s, stretch_s;
  std::vector<std::string> order_violations;
};

const PopulationResult& Population() {
  static const PopulationResult result = [] {
    PopulationResult r;
    const nlohmann::json family = nlohmann::json::parse(EmbeddedDefaultSceneText());
    for (int i = 0; i < kPlays; ++i) {
      const std::string name = "default.json#" + std::to_string(i);
      // The family's own seed: these are the plays `sample scenes/default.json` writes.
      const Scene scene = ParseScene(
          SampleConcreteScene(family, family["seed"].get<uint64_t>(), i, "default.json"), name);
      const Play play(scene);
      ++r.plays;
      const std::string violation = EventOrderViolation(play.events(), play.has_people());
      if (!violation.empty()) r.order_violations.push_back(name + ": " + violation);

      const double release = play.ReleaseTime();
      const auto first = play.EventTime("pitcher_first_movement");
      if (first) {
        (scene.play->pitcher.position == PitchingPosition::kWindup ? r.windup_s : r.stretch_s)
            .push_back(release - *first);
      }
      const BallFlight& flight = play.pitch_flight();
      r.worst_release_speed_diff_mph =
          std::max(r.worst_release_speed_diff_mph,
                   std::abs(MpsToMph(flight.VelocityAt(flight.StartTime()).norm()) -
                            scene.pitch.release_speed_mph));
      r.worst_release_jump_m =
          std::max(r.worst_release_jump_m,
                   (play.BallAt(release - 1e-6) - play.BallAt(release + 1e-6)).norm());

      if (const auto contact = play.EventTime("bat_ball_contact")) {
        ++r.contacts;
        const BatState bat = *play.BatAt(*contact);
        const Eigen::Vector3d ball = play.BallAt(*contact);
        const Eigen::Vector3d axis = bat.tip_m - bat.knob_m;
        const double s = std::clamp((ball - bat.knob_m).dot(axis) / axis.squaredNorm(), 0.0, 1.0);
        const double gap = (ball - bat.PointAt(s)).norm();
        r.worst_contact_excess_m = std::max(r.worst_contact_excess_m,
                                            gap - (scene.flight.ball_radius_m + bat.RadiusAt(s)));
      }

      const bool right_hander = scene.play->pitcher.hand == Hand::kRight;
      const int throwing_wrist =
          CocoIndex(right_hander ? CocoJoint::kRightWrist : CocoJoint::kLeftWrist);
      const auto swing = play.EventTime("swing_start");
      if (swing) {
        const PlayPerson& batter = play.people()[1];
        for (double t = *swing; t < *swing + 0.4 && t < scene.duration_s; t += 1e-3) {
          const Pose3d p = batter.pose_at(t);
          for (const auto& [s, w] :
               {std::pair{CocoJoint::kLeftShoulder, CocoJoint::kLeftWrist},
                std::pair{CocoJoint::kRightShoulder, CocoJoint::kRightWrist}}) {
            const double d =
                (p[CocoIndex(w)] - p[CocoIndex(s)]).norm() * 1.85 / batter.proportions.height_m;
            if (d < r.closest_wrist_to_shoulder_m) {
              r.closest_wrist_to_shoulder_m = d;
              r.closest_wrist_where = name + " t=" + std::to_string(t);
            }
          }
        }
      }
      for (const PlayPerson& person : play.people()) {
        const double ankle = person.proportions.AnkleHeight();
        Pose3d prev = person.pose_at(0);
        const Pose3d rest = prev;
        for (double t = kDt; t < scene.duration_s; t += kDt) {
          const Pose3d p = person.pose_at(t);
          for (const auto& [a, b] : RigidCocoBones()) {
            r.worst_bone_change_m = std::max(
                r.worst_bone_change_m, std::abs((p[CocoIndex(a)] - p[CocoIndex(b)]).norm() -
                                                (rest[CocoIndex(a)] - rest[CocoIndex(b)]).norm()));
          }
          for (int q = 0; q < kNumCocoJoints; ++q) {
            // Exempt: the pitcher's throwing wrist around the release, the
            // batter's wrists from the swing on.
            const bool wrist =
                q == CocoIndex(CocoJoint::kLeftWrist) || q == CocoIndex(CocoJoint::kRightWrist);
            if (person.role == "pitcher" && q == throwing_wrist && std::abs(t - release) < 0.3) {
              continue;
            }
            if (person.role == "batter" && wrist && swing && t > *swing - 0.02) continue;
            const double v = (p[q] - prev[q]).norm() / kDt;
            if (v > r.worst_speed_m_s) {
              r.worst_speed_m_s = v;
              r.worst_speed_where = name + " " + person.role + " " +
                                    std::string(kCocoJointNames[q]) + " t=" + std::to_string(t);
            }
          }
          for (CocoJoint a : {CocoJoint::kLeftAnkle, CocoJoint::kRightAnkle}) {
            const Eigen::Vector3d& v = p[CocoIndex(a)];
            const double ground = MoundGeometry::HeightAt(v.x(), v.y());
            r.worst_foot_below_ground_m =
                std::max(r.worst_foot_below_ground_m, ground + ankle - v.z());
          }
          prev = p;
        }
      }
    }
    std::printf(
        "[population] %d plays: worst bone change %.2e m, worst joint speed %.1f m/s (%s), worst "
        "foot below ground %.2e m, %d contacts (worst gap minus radii %.4f m), worst release "
        "speed difference %.2e mph; closest batter wrist to its shoulder in a swing %.3f m (%s)\n",
        r.plays, r.worst_bone_change_m, r.worst_speed_m_s, r.worst_speed_where.c_str(),
        r.worst_foot_below_ground_m, r.contacts, r.worst_contact_excess_m,
        r.worst_release_speed_diff_mph, r.closest_wrist_to_shoulder_m,
        r.closest_wrist_where.c_str());
    return r;
  }();
  return result;
}

TEST(PlayPopulation, TrueEventOrderHoldsInEverySampledPlay) {
  const PopulationResult& r = Population();
  EXPECT_EQ(r.plays, kPlays);
  EXPECT_TRUE(r.order_violations.empty()) << r.order_violations.front();
}

TEST(PlayPopulation, BonesKeepTheirLengths) { EXPECT_LT(Population().worst_bone_change_m, 1e-6); }

TEST(PlayPopulation, NoJointFasterThan40MetresPerSecondExceptWrists) {
  const PopulationResult& r = Population();
  EXPECT_LT(r.worst_speed_m_s, 40.0) << r.worst_speed_where;
}

TEST(PlayPopulation, FeetNeverSinkIntoTheGroundOrMound) {
  EXPECT_LT(Population().worst_foot_below_ground_m, 1e-6);
}

TEST(PlayPopulation, DeliveryTimesWindupInRangeStretchShorter) {
  const PopulationResult& r = Population();
  ASSERT_GT(r.windup_s.size(), 20u);
  ASSERT_GT(r.stretch_s.size(), 20u);
  const auto [wmin, wmax] = std::minmax_element(r.windup_s.begin(), r.windup_s.end());
  EXPECT_GE(*wmin, 0.9);
  EXPECT_LE(*wmax, 1.6);
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return s / v.size();
  };
  EXPECT_LT(mean(r.stretch_s), mean(r.windup_s) - 0.15);
  EXPECT_LT(*std::max_element(r.stretch_s.begin(), r.stretch_s.end()), *wmax);
}

TEST(PlayPopulation, ContactOnlyWhenBatAndBallMeetAndReleaseSpeedIsTheFlightsSpeed) {
  const PopulationResult& r = Population();
  EXPECT_GT(r.contacts, 10);
  EXPECT_LE(r.worst_contact_excess_m, 1e-6);
  EXPECT_LT(r.worst_release_speed_diff_mph, 1e-6);
  EXPECT_LT(r.worst_release_jump_m, 1e-3);
}

}  // namespace
}  // namespace lego
