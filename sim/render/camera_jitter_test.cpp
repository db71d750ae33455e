#include "sim/render/camera_jitter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "tracker/core/input_error.h"
#include "tracker/core/parallel.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

constexpr double kRadToDeg = 180.0 / kPi;

struct SeriesStats {
  double mean = 0, var = 0;
  std::vector<double> autocorr;  // at lags 0..max_lag samples
};

SeriesStats Stats(const std::vector<double>& x, int max_lag) {
  SeriesStats s;
  const double n = static_cast<double>(x.size());
  for (double v : x) s.mean += v;
  s.mean /= n;
  for (double v : x) s.var += (v - s.mean) * (v - s.mean);
  s.var /= n;
  for (int k = 0; k <= max_lag; ++k) {
    double c = 0;
    for (size_t i = 0; i + k < x.size(); ++i) c += (x[i] - s.mean) * (x[i + k] - s.mean);
    s.autocorr.push_back(c / n / s.var);
  }
  return s;
}

// Oracle: a stationary OU process with std σ and correlation time θ, sampled
// every dt (an AR(1) with φ = exp(-dt/θ)): the sample variance is σ² and the
// autocorrelation at lag k·dt is φ^k, within 4 standard errors (Bartlett's
// formulas for an AR(1)).
void ExpectOuStatistics(const CameraJitter& jitter, double t_begin, int axis, double std_deg,
                        double theta) {
  const double dt = theta / 4;
  const int n = 40000;
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = jitter.Angles(t_begin + i * dt)[axis] * kRadToDeg;
  const int lag1 = 4, lag2 = 8;  // θ and 2θ
  const SeriesStats s = Stats(x, lag2);
  const double phi = std::exp(-dt / theta);
  const double p2 = phi * phi;
  // Mean: Var(x̄) = σ²/n · (1 + φ)/(1 - φ).
  EXPECT_NEAR(s.mean, 0.0, 4 * std_deg * std::sqrt((1 + phi) / (1 - phi) / n)) << "axis " << axis;
  // Variance: Var(s²)/σ⁴ = 2/n · (1 + φ²)/(1 - φ²).
  const double var_se = std::sqrt(2.0 / n * (1 + p2) / (1 - p2));
  EXPECT_NEAR(s.var / (std_deg * std_deg), 1.0, 4 * var_se) << "axis " << axis;
  ::testing::Test::RecordProperty(
      "axis" + std::to_string(axis) + "_t" + std::to_string(static_cast<int>(t_begin)),
      "std " + std::to_string(std::sqrt(s.var)) + " (model " + std::to_string(std_deg) +
          "), r(theta) " + std::to_string(s.autocorr[lag1]) + " (model " +
          std::to_string(std::exp(-1.0)) + "), r(2 theta) " + std::to_string(s.autocorr[lag2]) +
          " (model " + std::to_string(std::exp(-2.0)) + ")");
  for (int k : {lag1, lag2}) {
    const double pk2 = std::pow(phi, 2 * k);
    const double r_se = std::sqrt(((1 + p2) * (1 - pk2) / (1 - p2) - 2 * k * pk2) / n);
    EXPECT_NEAR(s.autocorr[k], std::exp(-k * dt / theta), 4 * r_se)
        << "axis " << axis << " lag " << k * dt << " s";
  }
}

TEST(CameraJitter, StdAndAutocorrelationMatchTheParameters) {
  JitterOptions o;
  o.std_deg = Eigen::Vector3d(0.05, 0.02, 0.01);
  o.correlation_time_s = 0.1;
  const CameraJitter jitter(o, 42);
  for (int axis = 0; axis < 3; ++axis) {
    ExpectOuStatistics(jitter, 0.0, axis, o.std_deg[axis], o.correlation_time_s);
    // Backward in time (negative clock offsets) the process is the same.
    ExpectOuStatistics(jitter, -1000.0, axis, o.std_deg[axis], o.correlation_time_s);
  }
}

TEST(CameraJitter, SlowProcessIsSmoothBetweenRows) {
  JitterOptions o;
  o.std_deg = Eigen::Vector3d::Constant(0.1);
  o.correlation_time_s = 0.5;
  const CameraJitter jitter(o, 3);
  // Over one 1 ms row interval the angle changes by about σ·sqrt(2·dt/θ).
  double max_step = 0;
  for (int i = 0; i < 2000; ++i) {
    const double a = jitter.Angles(i * 1e-3)[0], b = jitter.Angles((i + 1) * 1e-3)[0];
    max_step = std::max(max_step, std::abs(b - a) * kRadToDeg);
  }
  EXPECT_LT(max_step, 5 * 0.1 * std::sqrt(2 * 1e-3 / 0.5));
  EXPECT_GT(max_step, 0);
}

TEST(CameraJitter, DeterministicWhateverTheQueryOrderAndThread) {
  JitterOptions o;
  o.std_deg = Eigen::Vector3d(0.03, 0.03, 0.02);
  const std::vector<double> times = {3.7, -2.25, 0.0, 0.0001, 12.5, -0.5};
  const CameraJitter forward(o, 9), backward(o, 9);
  std::vector<Eigen::Vector3d> a(times.size()), b(times.size()), c(times.size());
  for (size_t i = 0; i < times.size(); ++i) a[i] = forward.Angles(times[i]);
  for (size_t i = times.size(); i-- > 0;) b[i] = backward.Angles(times[i]);
  const CameraJitter parallel(o, 9);
  ParallelRunner(3).For(0, static_cast<int>(times.size()), [&](int b, int e) {
    for (int i = b; i < e; ++i) c[i] = parallel.Angles(times[i]);
  });
  for (size_t i = 0; i < times.size(); ++i) {
    EXPECT_EQ(a[i], b[i]) << times[i];
    EXPECT_EQ(a[i], c[i]) << times[i];
  }
  const CameraJitter other(o, 10);
  EXPECT_NE(other.Angles(3.7), a[0]);
  // The rotation is Ry(pan) Rx(tilt) Rz(roll) of those angles.
  const Eigen::Quaterniond q = forward.CamFromNominal(3.7);
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(a[0][0], Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(a[0][1], Eigen::Vector3d::UnitX()) *
                                    Eigen::AngleAxisd(a[0][2], Eigen::Vector3d::UnitZ()))
                                       .toRotationMatrix();
  EXPECT_LT((q.toRotationMatrix() - expected).norm(), 1e-12);
}

TEST(CameraJitter, ZeroAxisStaysZeroAndBadOptionsThrow) {
  JitterOptions o;
  o.std_deg = Eigen::Vector3d(0.02, 0.0, 0.0);
  const CameraJitter jitter(o, 5);
  for (double t : {0.0, 1.0, -1.0, 7.3}) {
    EXPECT_EQ(jitter.Angles(t)[1], 0.0);
    EXPECT_EQ(jitter.Angles(t)[2], 0.0);
  }
  JitterOptions bad = o;
  bad.correlation_time_s = 0;
  EXPECT_THROW(bad.Check(), InputError);
  bad = o;
  bad.std_deg[2] = -1;
  EXPECT_THROW(bad.Check(), InputError);
  EXPECT_THROW(CameraJitter(bad, 1), InputError);
}

}  // namespace
}  // namespace lego
