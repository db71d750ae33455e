#pragma once

namespace lego {

// Which side of the plate a batter hits from. A right-handed batter (kRight)
// stands on the third-base side (x < 0) facing +x and swings counter-clockwise
// seen from above; a left-handed batter is his mirror image in x.
enum class BatterSide { kRight, kLeft };

}  // namespace lego
