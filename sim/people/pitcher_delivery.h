#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "sim/people/pitcher_spec.h"
#include "sim/people/skeleton.h"
#include "sim/scene/mound_geometry.h"

namespace lego {

// A pitcher's personal mechanics, constant over his pitches.
struct PitcherStyle {
  double tempo = 1.0;            // duration multiplier of the pre-plant phases (> 1 slower)
  double leg_lift_height = 0.6;  // stride knee height at the windup's peak above the mound,
                                 // fraction of height (0.8 of it in the stretch)
  double stride_length =
      0.8;  // pivot ankle to stride ankle at foot plant (along -y), fraction of height; moved
            // into the range that puts the ball 0.05–0.45 m ahead of the stride ankle at the
            // extension, and lengthened (to at most 0.88) when the body cannot reach it
  double arm_slot_deg =
      45;  // shoulder->ball at release from horizontal seen from behind: 0 sidearm, 90 over the top
  double release_extension_m =
      1.95;  // release distance in front of the rubber's front edge (along -y)
  double release_height_m = 1.78;  // release height above the plate level

  // Throws InputError naming the field unless: tempo in [0.5, 2]; leg_lift_height
  // in [0.3, 0.75]; stride_length in [0.5, 1.0]; arm_slot_deg in [0, 90];
  // release_extension_m in [1.2, 2.6]; release_height_m in [1.0, 2.4]; all finite.
  void Check() const;
};

// A plausible style for pitcher `pitcher_id`, a pure function of (seed,
// pitcher_id) through its own PCG stream: tempo 0.85–1.2, leg lift 0.5–0.66,
// stride 0.72–0.88, arm slot 25–75°, extension 1.75–2.15 m, release height
// 1.6–1.95 m (higher slots tend to release higher). Always passes Check().
PitcherStyle DrawPitcherStyle(uint64_t seed, int pitcher_id);

// The full body motion of one pitch, a pure function of (spec, style, seed).
// World frame as in DESIGN.md; the pitcher starts on the rubber facing home
// (windup) or side-on with the glove shoulder toward home (stretch), throws
// toward -y and finishes facing home on the mound. A left-hander is the exact
// mirror image (x -> -x, left <-> right) of the right-hander with the same
// spec, style and seed.
//
// Guarantees: bones keep their lengths exactly (SolvePose); the set is still
// before FirstMovementTime(); FirstMovementTime() < LegPeakTime() <
// FootPlantTime() < ReleaseTime(); first movement to release takes
// ≈ 1.2·tempo s in the windup and ≈ 0.9·tempo s in the stretch (± a few %);
// the pivot ankle stays on the rubber at constant height from the set until
// its heel lifts 0.14·tempo s before foot plant; the stride ankle is fixed on
// the mound from FootPlantTime() on; ankles never go below the mound
// (MoundGeometry); the ball is at the style's extension and height at release
// when the body can reach it (else as close as the legs allow; the pitch type
// shifts the extension by up to −8 cm); at release the ball in the hand moves
// at 0.9 × 94 mph (× a pitch-type factor of 0.85–1) toward the middle of the
// plate, 2° above the straight line; only the throwing wrist and elbow exceed
// 40 m/s, between maximum external rotation and 20 ms after release.
class PitcherDelivery {
 public:
  // `seed` (with spec.pitcher_id) keys the pitch-to-pitch variation (tempo
  // ±2 %, release point ±1–2 cm); where the pitcher stands on the rubber
  // depends on pitcher_id alone. Throws InputError when spec or style fail
  // Check().
  PitcherDelivery(const PitcherSpec& spec, const PitcherStyle& style, uint64_t seed);

  // Joint positions at scene time t (held before the set and after the finish).
  Pose3d PoseAt(double t) const;
  const BodyProportions& proportions() const { return proportions_; }

  // Event times on the scene clock (pitcher_first_movement, pitcher_leg_peak —
  // the time the stride knee is highest —, pitcher_foot_plant, ball_release).
  double FirstMovementTime() const { return first_movement_s_; }
  double LegPeakTime() const { return leg_peak_s_; }
  double FootPlantTime() const { return foot_plant_s_; }
  double ReleaseTime() const { return release_s_; }
  // Time of maximum external rotation of the throwing shoulder (start of arm
  // acceleration), before ReleaseTime().
  double MaxExternalRotationTime() const { return mer_s_; }

  // Ball centre held in the throwing hand: BallHoldDistance() beyond the
  // throwing wrist along the forearm. Continuous in t; meaningful up to release.
  Eigen::Vector3d BallInHand(double t) const;
  // == BallInHand(ReleaseTime()).
  Eigen::Vector3d ReleasePoint() const;
  // d/dt BallInHand at ReleaseTime() (central difference, 0.1 ms), m/s.
  Eigen::Vector3d HandVelocityAtRelease() const;
  // Wrist-to-ball-centre distance, m (a fixed fraction of height).
  double BallHoldDistance() const;

 private:
  // A scalar C1 curve through keys (monotone cubic Hermite), held outside.
  class Curve {
   public:
    // Adds a key; a finite `slope` fixes the tangent there, NaN leaves it to
    // the monotone rule.
    void AddKey(double t, double v, double slope = std::numeric_limits<double>::quiet_NaN());
    double At(double t) const;

   private:
    double Tangent(size_t i) const;
    std::vector<double> t_, v_, slope_;
  };

  // Right-handed targets at t (before mirroring).
  BodyTargets RightHandedTargetsAt(double t) const;
  // Builds the body keys and the release arm angles.
  void Build();
  // Builds the throwing-arm angle curves with the given angular rates at
  // release (rad/s): internal rotation, abduction, horizontal abduction.
  void BuildArm(double rot_rate, double abd_rate, double hor_rate);

  PitcherSpec spec_;
  PitcherStyle style_;
  BodyProportions proportions_;
  bool mirror_ = false;
  // Per-pitcher draws (from the id): rubber position and stride direction;
  // per-pitch draws (from the seed and id): timing and release jitter.
  double rubber_x_m_ = 0, stride_x_m_ = 0, tempo_jitter_ = 1;
  double extension_jitter_m_ = 0, height_jitter_m_ = 0;
  KeyframedBody body_;
  Curve abduction_, horizontal_, flexion_, rotation_;
  double arm_blend_start_s_ = 0, arm_blend_end_s_ = 0;
  // Throwing-arm angles at release: abduction, horizontal, flexion, rotation.
  std::array<double, 4> arm_release_{};
  // Velocity added to the throwing wrist at release (right-handed frame).
  Eigen::Vector3d release_correction_ = Eigen::Vector3d::Zero();
  // Arm rates at release (internal rotation, abduction, horizontal), rad/s.
  Eigen::Vector3d release_rates_ = Eigen::Vector3d::Zero();
  double first_movement_s_ = 0, leg_peak_s_ = 0, foot_plant_s_ = 0, release_s_ = 0, mer_s_ = 0;
};

}  // namespace lego
