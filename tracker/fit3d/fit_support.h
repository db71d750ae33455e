#pragma once
// What the trajectory fits (nine-parameter and physical) share: the check of
// their observations and how they run Ceres.

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <optional>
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

// The mean observation time: the reference time of the fits' parameters
// (it keeps their time polynomial or integration short on both sides).
// `observations` must not be empty.
double MeanObservationTime(const std::vector<BlockObservation>& observations);

// A parameter block of a solved problem and its size.
struct CovarianceBlock {
  const double* values;
  int size;
};

// The covariance of each block at the solution (one Ceres computation),
// scaled by the residuals' own variance 2 * final_cost / (residuals -
// parameters), or by 1 when no degree of freedom is left; the matrices in
// the order of `blocks`. nullopt when Ceres cannot compute them (the problem
// is rank-deficient).
std::optional<std::vector<Eigen::MatrixXd>> ScaledCovariances(
    ceres::Problem* problem, const std::vector<CovarianceBlock>& blocks, double final_cost,
    int residuals, int parameters);

}  // namespace lego
