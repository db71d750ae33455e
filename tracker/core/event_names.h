#pragma once

#include <array>
#include <optional>
#include <string_view>

namespace lego {

// The game events: the simulated play's timeline (truth.json "events") and
// the tracker's event estimates (track.json "events"). Their names are the
// file formats' event strings.
enum class Event {
  kPitcherFirstMovement,
  kPitcherLegPeak,
  kPitcherFootPlant,
  kBallRelease,
  kBallPlateCrossing,
  kBatterLegLift,
  kBatterFootDown,
  kSwingStart,
  kBatBallContact,
  kBatterFirstStep,
  kBallReleaseFromArm,  // the tracker's release estimate from the pitcher's arm
};

inline constexpr std::array<Event, 11> kAllEvents = {
    Event::kPitcherFirstMovement, Event::kPitcherLegPeak,    Event::kPitcherFootPlant,
    Event::kBallRelease,          Event::kBallPlateCrossing, Event::kBatterLegLift,
    Event::kBatterFootDown,       Event::kSwingStart,        Event::kBatBallContact,
    Event::kBatterFirstStep,      Event::kBallReleaseFromArm};

// The one name table of the events.
inline const char* EventName(Event event) {
  switch (event) {
    case Event::kPitcherFirstMovement:
      return "pitcher_first_movement";
    case Event::kPitcherLegPeak:
      return "pitcher_leg_peak";
    case Event::kPitcherFootPlant:
      return "pitcher_foot_plant";
    case Event::kBallRelease:
      return "ball_release";
    case Event::kBallPlateCrossing:
      return "ball_plate_crossing";
    case Event::kBatterLegLift:
      return "batter_leg_lift";
    case Event::kBatterFootDown:
      return "batter_foot_down";
    case Event::kSwingStart:
      return "swing_start";
    case Event::kBatBallContact:
      return "bat_ball_contact";
    case Event::kBatterFirstStep:
      return "batter_first_step";
    case Event::kBallReleaseFromArm:
      return "ball_release_from_arm";
  }
  return "";
}

// The event named `name`; nullopt for any other string.
inline std::optional<Event> EventFromName(std::string_view name) {
  for (const Event event : kAllEvents) {
    if (name == EventName(event)) return event;
  }
  return std::nullopt;
}

}  // namespace lego
