#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/people/batter_motion.h"
#include "sim/people/fielders.h"
#include "sim/people/pitcher_delivery.h"
#include "sim/people/skeleton.h"
#include "sim/physics/ball_flight.h"
#include "sim/physics/bat_swing.h"
#include "sim/scene/play_spec.h"

namespace lego {

struct Scene;

// One game event, at a scene time.
struct PlayEvent {
  std::string name;  // one of the DESIGN names, e.g. "ball_release"
  double time_s = 0;
};

// Time of the first event named `name` in `events`; nullopt when absent.
std::optional<double> EventTimeIn(const std::vector<PlayEvent>& events, const std::string& name);

// A person on the field: a role, a body, and a pose at any time.
struct PlayPerson {
  std::string role;  // "pitcher", "batter", "catcher", "umpire"
  BodyProportions proportions;
  std::function<Pose3d(double t_s)> pose_at;
};

// A simulated play: the ball (in the pitcher's hand, in flight, batted or in
// the glove), the people, bat and glove at any scene time, the event
// timeline and the labels. Without a play section in the scene it is the
// ball alone, launched at pitch.release_m at pitch.release_time_s.
class Play {
 public:
  explicit Play(const Scene& scene);

  Eigen::Vector3d BallAt(double t_s) const;
  // The pitch as thrown (before any contact); flight().StartTime() is the release.
  const BallFlight& pitch_flight() const { return *pitch_flight_; }
  double ReleaseTime() const { return pitch_flight_->StartTime(); }
  // When the ball stops being a pitch in flight: caught, or hit.
  double BallInFlightUntil() const { return in_flight_until_s_; }

  bool has_people() const { return !people_.empty(); }
  const std::vector<PlayPerson>& people() const { return people_; }
  std::optional<BatState> BatAt(double t_s) const;
  std::optional<Eigen::Vector3d> GloveAt(double t_s) const;
  static constexpr double kGloveRadiusM = 0.13;

  // Events in time order; only those that happened.
  const std::vector<PlayEvent>& events() const { return events_; }
  std::optional<double> EventTime(const std::string& name) const;

  // Labels as the paper's metadata gives them.
  const std::string& pitch_type() const { return pitch_type_; }
  std::string pitching_position() const;  // "windup" / "stretch", "" without people
  std::string outcome() const;            // "take", "swing_miss", "foul", "in_play", ""
  std::string outcome_class() const;      // "no_swing", "swing_without_run", "run", ""

 private:
  std::string pitch_type_;
  std::shared_ptr<const BallFlight> pitch_flight_;
  double in_flight_until_s_ = 0;
  std::shared_ptr<const PitcherDelivery> pitcher_;
  std::shared_ptr<const BatterMotion> batter_;
  std::shared_ptr<const CatcherMotion> catcher_;
  std::shared_ptr<const UmpireMotion> umpire_;
  std::optional<double> catch_time_s_;
  PitchingPosition position_ = PitchingPosition::kWindup;
  std::vector<PlayPerson> people_;
  std::vector<PlayEvent> events_;
};

}  // namespace lego
