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

double MeanObservationTime(const std::vector<BlockObservation>& observations) {
  double sum = 0;
  for (const BlockObservation& o : observations) sum += o.time_s;
  return sum / observations.size();
}

std::optional<std::vector<Eigen::MatrixXd>> ScaledCovariances(
    ceres::Problem* problem, const std::vector<CovarianceBlock>& blocks, double final_cost,
    int residuals, int parameters) {
  ceres::Covariance::Options options;
  options.num_threads = 1;
  ceres::Covariance covariance(options);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (const CovarianceBlock& b : blocks) pairs.push_back({b.values, b.values});
  if (!covariance.Compute(pairs, problem)) return std::nullopt;
  const int dof = residuals - parameters;
  const double scale = dof > 0 ? 2 * final_cost / dof : 1.0;
  std::vector<Eigen::MatrixXd> out;
  for (const CovarianceBlock& b : blocks) {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(b.size, b.size);
    if (!covariance.GetCovarianceBlock(b.values, b.values, c.data())) return std::nullopt;
    out.push_back(scale * c);
  }
  return out;
}

}  // namespace lego
