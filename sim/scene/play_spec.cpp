#include "sim/scene/play_spec.h"

#include "tracker/core/input_error.h"

namespace lego {

void PlaySpec::Check() const {
  pitcher.Check();
  batter.Check();
  if (!(catcher_height_m > 1.2 && catcher_height_m < 2.3)) {
    throw InputError("play.catcher.height_m", "expected a height in (1.2, 2.3) m");
  }
  if (!(umpire_height_m > 1.2 && umpire_height_m < 2.3)) {
    throw InputError("play.umpire.height_m", "expected a height in (1.2, 2.3) m");
  }
}

}  // namespace lego
