#include "sim/sensors/calibration_error.h"

#include <Eigen/Geometry>
#include <cmath>
#include <pcg_random.hpp>

#include "tracker/core/input_error.h"
#include "tracker/core/random_streams.h"
#include "tracker/core/units.h"

namespace lego {

void CalibrationError::Check() const {
  const std::pair<const char*, double> fields[] = {{"focal_px", focal_px},
                                                   {"principal_point_px", principal_point_px},
                                                   {"rotation_deg", rotation_deg},
                                                   {"translation_m", translation_m},
                                                   {"clock_offset_frames", clock_offset_frames}};
  for (const auto& [name, v] : fields) {
    if (!(std::isfinite(v) && v >= 0)) {
      throw InputError(std::string("calibration_error.") + name,
                       "expected a standard deviation >= 0");
    }
  }
}

Camera PerturbCalibration(const Camera& camera, const CalibrationError& error, uint64_t seed) {
  error.Check();
  if (error.IsZero()) return camera;
  pcg32 rng(SplitMix64(seed ^ Fnv1a64("calibration/" + camera.name)), 7);
  Camera c = camera;
  // Always draw every value in the same order, so one field's error does not
  // depend on which others are on.
  const double df = StandardNormal(rng), dcx = StandardNormal(rng), dcy = StandardNormal(rng);
  Eigen::Vector3d w, dt;
  for (int i = 0; i < 3; ++i) w[i] = StandardNormal(rng);
  for (int i = 0; i < 3; ++i) dt[i] = StandardNormal(rng);
  const double fx = camera.fx + error.focal_px * df;
  c.fx = fx > 1e-3 * camera.fx ? fx : camera.fx;  // a 5-sigma-plus draw below 0 keeps the truth
  c.fy = camera.fy * c.fx / camera.fx;
  c.cx = camera.cx + error.principal_point_px * dcx;
  c.cy = camera.cy + error.principal_point_px * dcy;
  const Eigen::Vector3d centre = camera.CenterInWorld() + error.translation_m * dt;
  const Eigen::Vector3d omega = w * (error.rotation_deg * kPi / 180.0);
  Eigen::Quaterniond dq = Eigen::Quaterniond::Identity();
  if (omega.norm() > 0)
    dq = Eigen::Quaterniond(Eigen::AngleAxisd(omega.norm(), omega.normalized()));
  c.cam_from_world.rotation = (dq * camera.cam_from_world.rotation).normalized();
  c.cam_from_world.translation = -(c.cam_from_world.rotation * centre);
  // Drawn last, so the geometric errors are those of files before it existed.
  const double clock_frames = error.clock_offset_frames * (2 * Uniform01(rng) - 1);
  c.clock_offset_s = camera.clock_offset_s + clock_frames / camera.fps;
  c.clock_offset_known = error.clock_offset_known;
  return c;
}

}  // namespace lego
