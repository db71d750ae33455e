#pragma once
// The play section of a scene: a plain value type (sim/scene/play.h makes
// the moving play from it).

#include "sim/people/batter_spec.h"
#include "sim/people/pitcher_spec.h"

namespace lego {

// Who is on the field besides the ball ("play" in the scene file).
struct PlaySpec {
  PitcherSpec pitcher;
  BatterSpec batter;
  double catcher_height_m = 1.80;
  double umpire_height_m = 1.83;
  // Checks the pitcher and batter, then the catcher and umpire heights in
  // (1.2, 2.3) m; throws InputError naming the field.
  void Check() const;
};

}  // namespace lego
