#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <mutex>
#include <pcg_random.hpp>
#include <vector>

#include "sim/scene/render_options.h"

namespace lego {

// The jitter of one camera as a function of scene time: deterministic from
// `seed` (the same seed gives the same rotation at every time, whatever else
// was evaluated before and on which thread). The process is drawn exactly on a
// grid of step GridStep() anchored at t = 0 (x(0) from the stationary law,
// then forward and backward in time by the exact OU transition, each direction
// from its own random stream) and linearly interpolated between grid points.
// The grid grows on demand under a lock; Angles and CamFromNominal are
// thread-safe.
class CameraJitter {
 public:
  CameraJitter(const JitterOptions& options, uint64_t seed);

  // [pan, tilt, roll] in radians at scene time t_s.
  Eigen::Vector3d Angles(double t_s) const;
  // The rotation jittered_cam_from_nominal_cam at t_s: Ry(pan) · Rx(tilt) · Rz(roll).
  // A camera's jittered cam_from_world is this times the nominal one.
  Eigen::Quaterniond CamFromNominal(double t_s) const;
  // Grid step: correlation_time_s / 64, but at least 1e-4 s.
  double GridStep() const { return step_; }
  const JitterOptions& options() const { return options_; }

 private:
  // Extends forward_ (k >= 0) or backward_ (k < 0) to hold grid index k; under mu_.
  void GrowTo(long k) const;
  JitterOptions options_;
  double step_;
  mutable std::mutex mu_;
  // forward_[k] = x(k·step), backward_[k] = x(-k·step) (backward_[0] == forward_[0]).
  mutable std::vector<Eigen::Vector3d> forward_, backward_;
  mutable pcg32 forward_rng_, backward_rng_;
};

}  // namespace lego
