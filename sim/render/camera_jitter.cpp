#include "sim/render/camera_jitter.h"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "tracker/core/input_error.h"
#include "tracker/core/random_streams.h"
#include "tracker/core/units.h"

namespace lego {

namespace {
constexpr double kDegToRad = kPi / 180.0;
constexpr long kMaxGridPoints = 50'000'000;
}  // namespace

CameraJitter::CameraJitter(const JitterOptions& options, uint64_t seed)
    : options_(options),
      step_(std::max(options.correlation_time_s / 64.0, 1e-4)),
      forward_rng_(SplitMix64(seed ^ Fnv1a64("jitter/forward")), 1),
      backward_rng_(SplitMix64(seed ^ Fnv1a64("jitter/backward")), 2) {
  options_.Check();
  pcg32 start(SplitMix64(seed ^ Fnv1a64("jitter/start")), 3);
  Eigen::Vector3d x0;
  for (int i = 0; i < 3; ++i) x0[i] = options_.std_deg[i] * kDegToRad * StandardNormal(start);
  forward_.push_back(x0);
  backward_.push_back(x0);
}

void CameraJitter::GrowTo(long k) const {
  std::vector<Eigen::Vector3d>& v = k >= 0 ? forward_ : backward_;
  pcg32& rng = k >= 0 ? forward_rng_ : backward_rng_;
  const long need = std::labs(k);
  if (need >= kMaxGridPoints) {
    throw InputError("jitter",
                     fmt::format("time {:f} s is too far from 0 for the jitter grid", k * step_));
  }
  // Exact OU transition over one step: x' = ρ x + σ √(1 - ρ²) n.
  const double rho = std::exp(-step_ / options_.correlation_time_s);
  const double innovation = std::sqrt(std::max(0.0, 1.0 - rho * rho));
  while (static_cast<long>(v.size()) <= need) {
    Eigen::Vector3d x = v.back();
    for (int i = 0; i < 3; ++i) {
      x[i] = rho * x[i] + options_.std_deg[i] * kDegToRad * innovation * StandardNormal(rng);
    }
    v.push_back(x);
  }
}

Eigen::Vector3d CameraJitter::Angles(double t_s) const {
  if (!std::isfinite(t_s)) throw InputError("jitter", "time must be finite");
  const double u = t_s / step_;
  const long k0 = static_cast<long>(std::floor(u));
  const double f = u - static_cast<double>(k0);
  std::lock_guard<std::mutex> lock(mu_);
  auto at = [this](long k) -> const Eigen::Vector3d& {
    GrowTo(k);
    return k >= 0 ? forward_[k] : backward_[-k];
  };
  const Eigen::Vector3d a = at(k0);
  const Eigen::Vector3d b = at(k0 + 1);
  return a + (b - a) * f;
}

Eigen::Quaterniond CameraJitter::CamFromNominal(double t_s) const {
  const Eigen::Vector3d a = Angles(t_s);
  return (Eigen::AngleAxisd(a[0], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(a[1], Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(a[2], Eigen::Vector3d::UnitZ()))
      .normalized();
}

}  // namespace lego
