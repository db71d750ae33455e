#pragma once

// Field geometry that the simulator and the tracker both use (world frame,
// metres: origin at the rear point of home plate, +x toward the first-base
// side, +y toward the pitcher, z up; docs/formats.md, DESIGN.md).

#include <Eigen/Core>

namespace lego {

// First base: 90 ft (27.432 m) from the rear point of home plate along the
// first-base foul line, which runs at 45 degrees between +x and +y.
inline constexpr double kFirstBaseXYM = 27.432 * 0.70710678118654752;
inline const Eigen::Vector3d kFirstBaseM(kFirstBaseXYM, kFirstBaseXYM, 0.0);

}  // namespace lego
