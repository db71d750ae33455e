#pragma once
// The pitcher of one pitch as the scene describes him: a plain value type
// (the delivery that moves him is sim/people/pitcher_delivery.h).

#include <string>

namespace lego {

// How the pitcher starts: the windup (facing home, rocker step, pivot, high
// leg lift) or the stretch (side-on, quicker, lower lift, no rocker step).
enum class PitchingPosition { kWindup, kStretch };

// Throwing hand.
enum class Hand { kRight, kLeft };

// One pitch's delivery as scene input.
struct PitcherSpec {
  int pitcher_id = 0;
  Hand hand = Hand::kRight;
  PitchingPosition position = PitchingPosition::kWindup;
  double height_m = 1.90;
  double first_movement_time_s = 0.2;  // scene clock time of the first movement out of the set
  std::string pitch_type = "FF";       // Statcast code; unknown codes move like a fastball

  // Throws InputError naming the field unless pitcher_id >= 0, height_m in
  // [1.5, 2.2], first_movement_time_s finite, pitch_type not empty.
  void Check() const;
};

}  // namespace lego
