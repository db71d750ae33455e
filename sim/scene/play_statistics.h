#pragma once

// What a population of simulated plays looks like, without rendering: per
// play the pitch's speed, spin and movement and the event intervals, and per
// pitch type and pitching position their spread, beside the Statcast
// averages of shared/REFERENCE.md. Behind the `stats` verb.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sim/scene/play.h"
#include "sim/scene/scene.h"

namespace lego {

// One simulated play.
struct PlaySummary {
  std::string scene_file;
  std::string pitch_type;
  std::string position;  // "windup", "stretch", "" (no people)
  std::string hand;      // "right", "left", ""
  std::string outcome;   // Play::outcome()
  double release_speed_mph = 0;
  double spin_rpm = 0;
  double start_speed_mph = 0;  // PITCHf/x, at y = 50 ft
  // PITCHf/x movement (40 ft to the plate front), inches, seen from the catcher.
  double pfx_x_in = 0, pfx_z_in = 0;
  // Statcast-style break over the whole flight (release to plate front):
  // 1/2 a T^2 with the fitted constant accelerations, gravity removed from
  // the vertical ("induced vertical break"); the horizontal one is signed to
  // the pitcher's arm side (negative = toward the arm side for either hand,
  // the sign Statcast uses for a right-hander).
  double induced_vertical_break_in = 0;
  double horizontal_break_in = 0;
  std::optional<double> first_movement_to_release_s;
  std::optional<double> leg_peak_to_release_s;
  std::optional<double> foot_plant_to_release_s;
  std::optional<double> release_to_plate_s;
  std::optional<double> swing_start_to_contact_s;
  // The first pair of events out of the required order, e.g.
  // "pitcher_foot_plant (1.30 s) is not before ball_release (1.28 s)"; "" when
  // the order holds.
  std::string event_order_violation;
};

// The required true event order: pitcher_first_movement < pitcher_leg_peak <
// pitcher_foot_plant < ball_release < ball_plate_crossing, and batter_leg_lift
// < batter_foot_down < swing_start < bat_ball_contact < batter_first_step,
// each over the events that happened (the four pitcher events must all exist
// when the play has people; without people only release < plate crossing).
// Returns "" when it holds, else the first violation.
std::string EventOrderViolation(const std::vector<PlayEvent>& events, bool has_people);

PlaySummary SummarisePlay(const Scene& scene, const Play& play);

// Sample statistics of a set of values (sd is the unbiased one; 0 for n < 2).
struct Spread {
  int n = 0;
  double mean = 0, sd = 0, min = 0, max = 0;
};
Spread SpreadOf(const std::vector<double>& values);

// The plays of one pitch type and position.
struct PlayGroupStats {
  std::string pitch_type, position;
  int plays = 0;
  Spread release_speed_mph, spin_rpm, induced_vertical_break_in, horizontal_break_in, pfx_x_in,
      pfx_z_in, first_movement_to_release_s, release_to_plate_s;
};

// Groups by (pitch type in PitchTypeTable order, then windup before stretch).
std::vector<PlayGroupStats> GroupPlays(const std::vector<PlaySummary>& plays);

// "legotracker.play_stats/1": every play and every group.
nlohmann::json PlayStatisticsToJson(const std::vector<PlaySummary>& plays,
                                    const std::vector<PlayGroupStats>& groups);

// A terminal table: per group the mean ± sd of speed, spin, breaks and the
// delivery and flight times, with the Statcast means of REFERENCE.md beside
// speed, spin and break where it gives them; then the event-order tally.
std::string FormatPlayStatistics(const std::vector<PlaySummary>& plays,
                                 const std::vector<PlayGroupStats>& groups);

}  // namespace lego
