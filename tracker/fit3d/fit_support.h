#pragma once
// What the trajectory fits (nine-parameter and physical) share: the check of
// their observations and how they run Ceres.

#include <ceres/ceres.h>

#include <vector>

#include "tracker/core/camera.h"
#include "tracker/fit3d/block_observation.h"

namespace lego {

// Throws InputError naming "observations[i].block" for a block index outside
// `cameras`, or "observations[i]" for a time or pixel that is not finite.
void CheckBlockObservations(const std::vector<BlockObservation>& observations,
                            const std::vector<Camera>& cameras);

// Ceres with dense QR on one thread, silent, tolerances at 1e-14 (the fits
// are small; they run until the cost stops moving).
ceres::Solver::Summary SolveQuietly(ceres::Problem* problem, int max_iterations);

}  // namespace lego
