#include "sim/scene/play.h"

#include "sim/physics/air_density.h"
#include "sim/physics/pitch_launch.h"
#include "sim/scene/scene.h"
#include "tracker/core/event_names.h"
#include "tracker/core/input_error.h"
#include "tracker/core/roles.h"

namespace lego {
namespace {

// The catcher's glove meets the pitch in this plane.
constexpr double kCatchPlaneY = CatcherMotion::kGlovePlaneYM;
// The umpire is set in his stance this long before the release.
constexpr double kUmpireSetBeforeReleaseS = 0.3;

}  // namespace

Play::Play(const Scene& scene) : pitch_type_(scene.pitch.type) {
  const double air_density = AirDensityKgPerM3(scene.weather);
  PitchSpec pitch = scene.pitch;
  if (scene.play) {
    const PlaySpec& spec = *scene.play;
    const PitcherStyle style = DrawPitcherStyle(scene.seed, spec.pitcher.pitcher_id);
    pitcher_ = std::make_shared<PitcherDelivery>(spec.pitcher, style, scene.seed);
    position_ = spec.pitcher.position;
    pitch.release_m = pitcher_->ReleasePoint();
    pitch.release_time_s = pitcher_->ReleaseTime();
  }
  pitch_flight_ = std::make_shared<BallFlight>(SimulatePitch(pitch, air_density, scene.flight));
  in_flight_until_s_ = pitch_flight_->EndTime();
  const std::optional<double> crossing = pitch_flight_->TimeAtY(PitchSpec::kPlateFrontYM);
  if (!scene.play) {
    events_.push_back({EventName(Event::kBallRelease), pitch_flight_->StartTime()});
    if (crossing) events_.push_back({EventName(Event::kBallPlateCrossing), *crossing});
    return;
  }

  const PlaySpec& spec = *scene.play;
  batter_ = std::make_shared<BatterMotion>(spec.batter, *pitch_flight_, pitch_flight_->StartTime(),
                                           scene.seed);
  const std::optional<double> contact = batter_->ContactTime();
  const std::optional<double> catch_time = pitch_flight_->TimeAtY(kCatchPlaneY);
  const Eigen::Vector3d glove_target =
      catch_time ? pitch_flight_->PositionAt(*catch_time) : Eigen::Vector3d(0, kCatchPlaneY, 0.6);
  const double glove_time = catch_time ? *catch_time : pitch_flight_->EndTime();
  catcher_ = std::make_shared<CatcherMotion>(spec.catcher_height_m, glove_target, glove_time,
                                             Hand::kLeft, scene.seed);
  umpire_ = std::make_shared<UmpireMotion>(
      spec.umpire_height_m, spec.batter.side == BatterSide::kRight,
      pitcher_->ReleaseTime() - kUmpireSetBeforeReleaseS, scene.seed);
  if (contact) {
    in_flight_until_s_ = *contact;
  } else if (catch_time) {
    in_flight_until_s_ = *catch_time;
    catch_time_s_ = catch_time;
  }

  auto pitcher = pitcher_;
  auto batter = batter_;
  auto catcher = catcher_;
  auto umpire = umpire_;
  people_.push_back({RoleName(Role::kPitcher), pitcher->proportions(),
                     [pitcher](double t) { return pitcher->PoseAt(t); }});
  people_.push_back({RoleName(Role::kBatter), batter->proportions(),
                     [batter](double t) { return batter->PoseAt(t); }});
  people_.push_back({RoleName(Role::kCatcher), catcher->proportions(),
                     [catcher](double t) { return catcher->PoseAt(t); }});
  people_.push_back({RoleName(Role::kUmpire), umpire->proportions(),
                     [umpire](double t) { return umpire->PoseAt(t); }});

  auto add = [&](Event event, std::optional<double> t) {
    if (t) events_.push_back({EventName(event), *t});
  };
  add(Event::kPitcherFirstMovement, pitcher_->FirstMovementTime());
  add(Event::kPitcherLegPeak, pitcher_->LegPeakTime());
  add(Event::kPitcherFootPlant, pitcher_->FootPlantTime());
  add(Event::kBallRelease, pitcher_->ReleaseTime());
  add(Event::kBatterLegLift, batter_->LegLiftTime());
  add(Event::kBatterFootDown, batter_->FootDownTime());
  add(Event::kSwingStart, batter_->SwingStartTime());
  add(Event::kBatBallContact, contact);
  if (crossing && (!contact || *crossing < *contact)) add(Event::kBallPlateCrossing, crossing);
  add(Event::kBatterFirstStep, batter_->FirstStepTime());
  std::stable_sort(events_.begin(), events_.end(),
                   [](const PlayEvent& a, const PlayEvent& b) { return a.time_s < b.time_s; });
}

Eigen::Vector3d Play::BallAt(double t) const {
  if (pitcher_ && t < pitcher_->ReleaseTime()) return pitcher_->BallInHand(t);
  if (batter_ && batter_->ContactTime()) return batter_->BallPositionAt(t);
  if (catch_time_s_ && t >= *catch_time_s_) return *GloveAt(t);
  return pitch_flight_->PositionAt(t);
}

std::optional<BatState> Play::BatAt(double t) const {
  if (!batter_) return std::nullopt;
  return batter_->BatAt(t);
}

std::optional<Eigen::Vector3d> Play::GloveAt(double t) const {
  if (!catcher_) return std::nullopt;
  return catcher_->GloveAt(t);
}

std::optional<double> EventTimeIn(const std::vector<PlayEvent>& events, const std::string& name) {
  for (const auto& e : events) {
    if (e.name == name) return e.time_s;
  }
  return std::nullopt;
}

std::optional<double> Play::EventTime(const std::string& name) const {
  return EventTimeIn(events_, name);
}

std::string Play::pitching_position() const {
  if (!pitcher_) return "";
  return position_ == PitchingPosition::kWindup ? "windup" : "stretch";
}

std::string Play::outcome() const {
  if (!batter_) return "";
  switch (batter_->Outcome()) {
    case PlayOutcome::kNoSwing:
      return "take";
    case PlayOutcome::kSwingMiss:
      return "swing_miss";
    case PlayOutcome::kFoul:
      return "foul";
    case PlayOutcome::kInPlay:
      return "in_play";
  }
  return "";
}

std::string Play::outcome_class() const {
  if (!batter_) return "";
  switch (batter_->Outcome()) {
    case PlayOutcome::kNoSwing:
      return "no_swing";
    case PlayOutcome::kSwingMiss:
    case PlayOutcome::kFoul:
      return "swing_without_run";
    case PlayOutcome::kInPlay:
      return "run";
  }
  return "";
}

}  // namespace lego
