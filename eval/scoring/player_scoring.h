#pragma once

// Scores of the player, event and bat modules of one block against truth:
// localization (right person, swaps, joint error), event frame errors, bat
// tip and base, glove.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sim/truth/truth.h"
#include "tracker/pipeline/track_result.h"

namespace lego {

struct LocalizationScore {
  std::string role;
  // Frames in which the true target has at least half its joints in the image.
  int frames_with_target = 0;
  // Of those: the tracker's person is the target (its torso-leg box overlaps
  // the target's true one best among all true people; with no overlap, the
  // target's box centre is the nearest), is someone else, or is missing.
  int frames_right = 0, frames_wrong = 0, frames_missing = 0;
  // Frames in which the target is in the truth but has fewer than half its
  // joints in the image (walked out of view, at the frame's edge). They are
  // not in frames_with_target nor in the share: the tracker cannot be right
  // or wrong about someone it cannot see. Of those, the frames in which the
  // tracker still reported a person (a partly visible target, or someone
  // else), counted apart.
  int frames_out_of_view = 0, frames_out_of_view_found = 0;
  // Changes between right and wrong identity over consecutive found frames.
  int swaps = 0;
  // Mean |filtered joint - true joint| over valid trajectory joints whose true
  // joint is in the image, px (NaN when none).
  double mean_joint_error_px = 0;
  int joint_samples = 0;
  double ShareRight() const;
};

// One event of one block: the tracker's frame and the true one (either may be
// missing: no truth event when the batter does not run, no estimate when the
// detector found none).
struct EventComparison {
  std::string name;  // "first_movement", "batter_first_step", ...
  std::optional<int> estimate_frame, truth_frame;
  // Non-empty when the truth cannot judge an estimate in this block (the
  // pitcher's legs out of view at his image leg peak, ...): the play counts
  // neither as a hit nor as a miss. truth_frame may still be given.
  std::string not_scorable_reason;
  bool Scorable() const { return not_scorable_reason.empty(); }
  // estimate - truth; nullopt when either is missing or not scorable.
  std::optional<int> Error() const;
};

struct PlayerModuleScores {
  std::vector<LocalizationScore> localization;
  // Every event compared, in a fixed order: first_movement (vs the block's
  // image leg peak, BlockTruth::pitcher_leg_peak_image, the paper's f^h;
  // not scorable unless that is), first_movement_world (vs the world-height
  // peak pitcher_leg_peak), first_movement_run (vs pitcher_first_movement),
  // release_from_arm (vs ball_release), batter_leg_lift, batter_foot_down,
  // batter_first_step. The *_error fields below are their errors.
  std::vector<EventComparison> events;
  // Estimate minus truth, frames of this block; nullopt when either is missing.
  // The paper defines the pitcher's first movement as "the moment the leg is
  // raised", refined to the highest leg: first_movement_error compares the
  // tracker's (refined) first movement with the block's image leg peak,
  // first_movement_world_error with the world-height peak pitcher_leg_peak;
  // first_movement_run_error its unrefined run start with the true start of
  // the delivery (pitcher_first_movement).
  std::optional<int> first_movement_error, first_movement_world_error, first_movement_run_error,
      batter_leg_lift_error, batter_foot_down_error, batter_first_step_error,
      release_from_arm_error;
  // Swing frames: swing start to contact (or 0.15 s after the swing start
  // without contact) with the bat's knob or tip in the image; those where the
  // tracker's tip and base are both within bat_max_px of the true tip and knob.
  int swing_frames = 0, bat_frames_within = 0;
  // Frames with the true glove in the image; those where the tracked glove
  // centre is within glove_max_px of it.
  int glove_frames = 0, glove_frames_within = 0;
  nlohmann::json ToJson() const;
};

struct PlayerScoringOptions {
  double bat_max_px = 10;
  double glove_max_px = 10;
};

// Scores block `block_index` of `truth` against `track` (which must hold
// players). Events are looked up by their DESIGN names in truth.events.
PlayerModuleScores ScorePlayers(const Truth& truth, size_t block_index, const BlockTrack& track,
                                const PlayerScoringOptions& options = {});

}  // namespace lego
