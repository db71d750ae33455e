#include "tracker/fit3d/fit_support.h"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "tracker/core/input_error.h"

namespace lego {

void CheckBlockObservations(const std::vector<BlockObservation>& observations,
                            const std::vector<Camera>& cameras) {
  for (size_t i = 0; i < observations.size(); ++i) {
    const BlockObservation& o = observations[i];
    const std::string where = fmt::format("observations[{}]", i);
    if (o.block < 0 || o.block >= static_cast<int>(cameras.size())) {
      throw InputError(where + ".block", fmt::format("expected a camera index in [0, {}), got {}",
                                                     cameras.size(), o.block));
    }
    if (!std::isfinite(o.time_s) || !o.pixel.allFinite()) {
      throw InputError(where, "time_s and pixel must be finite");
    }
  }
}

ceres::Solver::Summary SolveQuietly(ceres::Problem* problem, int max_iterations) {
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = max_iterations;
  solver_options.function_tolerance = 1e-14;
  solver_options.gradient_tolerance = 1e-14;
  solver_options.parameter_tolerance = 1e-14;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, problem, &summary);
  return summary;
}

}  // namespace lego
