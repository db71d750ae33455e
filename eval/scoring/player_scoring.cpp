#include "eval/scoring/player_scoring.h"

#include <cmath>
#include <limits>

#include "tracker/core/event_names.h"

namespace lego {
namespace {

std::optional<PixelBox> TrueTorsoLegBox(const PersonFrameTruth& p) {
  PersonPose pose;
  for (int j = 0; j < kNumCocoJoints; ++j) {
    pose.joints[j].px = p.joints_px[j];
    pose.joints[j].confidence = p.in_image[j] ? 1.0 : 0.0;
  }
  return TorsoLegBox(pose);
}

LocalizationScore ScoreRole(const BlockTruth& block, const PlayerTrack& player,
                            const PlayerScoringOptions&) {
  LocalizationScore s;
  s.role = player.role;
  std::optional<bool> last_right;
  double error_sum = 0;
  for (size_t n = 0; n < block.frames.size(); ++n) {
    const FrameTruth& f = block.frames[n];
    const PersonFrameTruth* target = RoleIn(f, player.role);
    if (!target) continue;
    const LocalizedFrame* lf =
        n < player.localized.frames.size() ? &player.localized.frames[n] : nullptr;
    if (!MostlyInImage(*target)) {
      ++s.frames_out_of_view;
      if (lf && lf->Found()) ++s.frames_out_of_view_found;
      continue;
    }
    ++s.frames_with_target;
    if (!lf || !lf->Found()) {
      ++s.frames_missing;
      continue;
    }
    // Identity: the true person whose torso-leg box overlaps the tracked one
    // most; with no overlap at all, the one whose box centre is nearest.
    double best_iou = 0, best_distance = std::numeric_limits<double>::infinity();
    const PersonFrameTruth* best = nullptr;
    const PersonFrameTruth* nearest = nullptr;
    for (const PersonFrameTruth& p : f.people) {
      const auto box = TrueTorsoLegBox(p);
      if (!box) continue;
      const double iou = IntersectionOverUnion(lf->box, *box);
      if (iou > best_iou) {
        best_iou = iou;
        best = &p;
      }
      const double d = (box->Centre() - lf->box.Centre()).norm();
      if (d < best_distance) {
        best_distance = d;
        nearest = &p;
      }
    }
    const bool right = (best ? best : nearest) == target;
    (right ? s.frames_right : s.frames_wrong)++;
    if (last_right && *last_right != right) ++s.swaps;
    last_right = right;
  }
  // Joint error of the filtered trajectory.
  const JointTrajectory& t = player.joints;
  for (int i = 0; i < t.NumFrames(); ++i) {
    const int n = t.first_frame + i;
    if (n < 0 || n >= static_cast<int>(block.frames.size())) continue;
    const PersonFrameTruth* target = RoleIn(block.frames[n], player.role);
    if (!target) continue;
    for (int j = 0; j < 12; ++j) {
      const int coco = static_cast<int>(kBodyJoints[j]);
      if (!t.valid[i][j] || !target->in_image[coco]) continue;
      error_sum += (t.px[i][j] - target->joints_px[coco]).norm();
      ++s.joint_samples;
    }
  }
  s.mean_joint_error_px =
      s.joint_samples ? error_sum / s.joint_samples : std::numeric_limits<double>::quiet_NaN();
  return s;
}

nlohmann::json OrNull(const std::optional<int>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

std::optional<int> EventComparison::Error() const {
  if (!estimate_frame || !truth_frame || !Scorable()) return std::nullopt;
  return *estimate_frame - *truth_frame;
}

double LocalizationScore::ShareRight() const {
  return frames_with_target ? static_cast<double>(frames_right) / frames_with_target : 0.0;
}

nlohmann::json PlayerModuleScores::ToJson() const {
  nlohmann::json loc = nlohmann::json::array();
  for (const LocalizationScore& l : localization) {
    loc.push_back({{"role", l.role},
                   {"frames_with_target", l.frames_with_target},
                   {"frames_right", l.frames_right},
                   {"frames_wrong", l.frames_wrong},
                   {"frames_missing", l.frames_missing},
                   {"frames_out_of_view", l.frames_out_of_view},
                   {"frames_out_of_view_found", l.frames_out_of_view_found},
                   {"share_right", l.ShareRight()},
                   {"swaps", l.swaps},
                   {"mean_joint_error_px", std::isnan(l.mean_joint_error_px)
                                               ? nlohmann::json(nullptr)
                                               : nlohmann::json(l.mean_joint_error_px)}});
  }
  nlohmann::json events = nlohmann::json::object();
  for (const EventComparison& e : this->events) {
    events[e.name] = {{"estimate_frame", OrNull(e.estimate_frame)},
                      {"truth_frame", OrNull(e.truth_frame)},
                      {"error_frames", OrNull(e.Error())},
                      {"scorable", e.Scorable()}};
    if (!e.Scorable()) events[e.name]["not_scorable_reason"] = e.not_scorable_reason;
  }
  return {{"localization", loc},
          {"events", events},
          {"first_movement_error_frames", OrNull(first_movement_error)},
          {"first_movement_world_error_frames", OrNull(first_movement_world_error)},
          {"first_movement_run_error_frames", OrNull(first_movement_run_error)},
          {"batter_leg_lift_error_frames", OrNull(batter_leg_lift_error)},
          {"batter_foot_down_error_frames", OrNull(batter_foot_down_error)},
          {"batter_first_step_error_frames", OrNull(batter_first_step_error)},
          {"release_from_arm_error_frames", OrNull(release_from_arm_error)},
          {"bat", {{"swing_frames", swing_frames}, {"tip_and_base_within", bat_frames_within}}},
          {"glove", {{"frames", glove_frames}, {"within", glove_frames_within}}}};
}

PlayerModuleScores ScorePlayers(const Truth& truth, size_t block_index, const BlockTrack& track,
                                const PlayerScoringOptions& options) {
  PlayerModuleScores s;
  if (!track.players || block_index >= truth.blocks.size()) return s;
  const BlockTruth& block = truth.blocks[block_index];
  const PlayTrack& p = *track.players;
  for (const std::optional<PlayerTrack>* role : {&p.pitcher, &p.batter}) {
    if (*role) s.localization.push_back(ScoreRole(block, **role, options));
  }
  std::optional<int> leg_lift, foot_down, first_step;
  if (p.batter_events.leg_lift) {
    leg_lift = p.batter_events.leg_lift->leg_lift_frame;
    foot_down = p.batter_events.leg_lift->foot_down_frame;
  }
  if (p.batter_events.first_step) first_step = p.batter_events.first_step->frame;
  auto compare = [&](const char* name, std::optional<int> estimate, Event truth_event) {
    s.events.push_back(
        {name, estimate, EventFrame(truth, block_index, EventName(truth_event)), ""});
    return s.events.back().Error();
  };
  const ImageLegPeakTruth& peak = block.pitcher_leg_peak_image;
  s.events.push_back({"first_movement", p.first_movement.frame, peak.frame,
                      peak.Scorable() ? "" : ImageLegPeakStatusName(peak.status)});
  s.first_movement_error = s.events.back().Error();
  s.first_movement_world_error =
      compare("first_movement_world", p.first_movement.frame, Event::kPitcherLegPeak);
  s.first_movement_run_error =
      compare("first_movement_run", p.first_movement.run_first_frame, Event::kPitcherFirstMovement);
  s.release_from_arm_error =
      compare("release_from_arm", p.release_from_arm.release_frame, Event::kBallRelease);
  // The batter's events are scored under their own names.
  auto compare_event = [&](Event event, std::optional<int> estimate) {
    return compare(EventName(event), estimate, event);
  };
  s.batter_leg_lift_error = compare_event(Event::kBatterLegLift, leg_lift);
  s.batter_foot_down_error = compare_event(Event::kBatterFootDown, foot_down);
  s.batter_first_step_error = compare_event(Event::kBatterFirstStep, first_step);

  // Bat over the swing.
  if (const auto swing = EventFrame(truth, block_index, EventName(Event::kSwingStart))) {
    const auto contact = EventFrame(truth, block_index, EventName(Event::kBatBallContact));
    const int last = contact ? *contact : *swing + static_cast<int>(std::lround(0.15 * track.fps));
    for (int n = std::max(0, *swing); n <= last && n < static_cast<int>(block.frames.size()); ++n) {
      const auto& bat = block.frames[n].bat;
      if (!bat || !(bat->knob_in_image || bat->tip_in_image)) continue;
      ++s.swing_frames;
      for (const BatObservation& o : p.bat.points) {
        if (o.frame != n || !o.ends) continue;
        if ((o.ends->tip_px - bat->tip_px).norm() <= options.bat_max_px &&
            (o.ends->base_px - bat->knob_px).norm() <= options.bat_max_px) {
          ++s.bat_frames_within;
        }
      }
    }
  }
  // Glove.
  for (size_t n = 0; n < block.frames.size(); ++n) {
    const auto& g = block.frames[n].glove;
    if (!g || !g->in_image) continue;
    ++s.glove_frames;
    for (const GloveObservation& o : p.glove) {
      if (o.frame == static_cast<int>(n) &&
          (o.centre_px - g->pixel).norm() <= options.glove_max_px) {
        ++s.glove_frames_within;
      }
    }
  }
  return s;
}

}  // namespace lego
