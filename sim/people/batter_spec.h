#pragma once
// The batter of one pitch as the scene describes him: a plain value type
// (the motion that moves him is sim/people/batter_motion.h).

#include "sim/physics/bat_side.h"

namespace lego {

// What happens to a pitch at the plate. As an intent it is what the batter
// tries; as an outcome (BatterMotion::Outcome) it is what physically happened:
// kNoSwing (no swing, no contact), kSwingMiss (swing, no contact), kFoul
// (contact, the ball leaves outside the ±45° fair lines), kInPlay (contact,
// fair; the batter runs).
enum class PlayOutcome { kNoSwing, kSwingMiss, kFoul, kInPlay };

// One batter facing one pitch.
struct BatterSpec {
  int batter_id = 0;  // keys the batter's style (with the scene seed)
  BatterSide side = BatterSide::kRight;
  double height_m = 1.85;
  PlayOutcome intent = PlayOutcome::kInPlay;
  // The executed swing runs this much later (+) or earlier (-) than the one
  // planned for the intent; contact is then whatever happens in 3D.
  double timing_error_s = 0;

  // Throws InputError naming the field unless batter_id >= 0, height_m in
  // [1.5, 2.2], timing_error_s finite and within ±0.2 s.
  void Check() const;
};

}  // namespace lego
