#pragma once

// The plane-vs-3D study (issue 18): how far the paper's single-camera
// vertical-plane speed is off, per camera side, height, distance and frame
// rate, because a real pitch does not fly in the plane x = 0; and how the
// multi-block fit of two opposite cameras does on the same observations. No
// rendering: the true ball is projected through each camera.

#include <Eigen/Core>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/study/plane_study_spec.h"
#include "tracker/ball/plane_speed.h"
#include "tracker/core/camera.h"

namespace lego {

// One pitch's truth, as the study needs it.
struct StudyPitch {
  int index = 0;
  std::string pitch_type;
  bool left_handed = false;
  std::function<Eigen::Vector3d(double)> ball_at;  // world position at scene time t
  double release_time_s = 0;
  // Observations are made up to here (the plate crossing, or contact if earlier).
  double end_time_s = 0;
  double release_speed_mps = 0;  // |v| at the release
  // |v| where the ball is 50 ft from the plate: PITCHf/x's start_speed, what
  // MLBAM's labels gave before Statcast (NaN when the flight never gets there).
  double start_speed_50ft_mps = 0;
  Eigen::Vector3d release_m = Eigen::Vector3d::Zero();
  double plate_x_m = 0;  // x where the ball crosses the front of the plate
};

// The family with every pitcher's hand set to `hand` ("right", "left");
// unchanged for "family". Throws InputError naming `file` when a hand is
// asked for and the family has no "/play/pitcher".
nlohmann::json WithPitcherHand(const nlohmann::json& family, const std::string& hand,
                               const std::string& file);

// `plays` pitches of the scene family `family` (read from `file`, for
// messages): concrete scene i = SampleConcreteScene(family, seed, i), its
// Play. Throws InputError naming the file for a bad family or scene.
std::vector<StudyPitch> SampleStudyPitches(const nlohmann::json& family, const std::string& file,
                                           int plays, uint64_t seed);

// The camera of configuration `config`, side 0 = as given, 1 = mirrored
// across x = 0 (clock offset 0, no distortion, global shutter).
Camera StudyCamera(const PlaneStudyConfig& config, int side);
// The narrowest horizontal field of view of a camera at `position_m` looking
// at `look_at_m` (width x height pixels) in which the whole pitch, release
// to plate of either hand, lies inside the central 80 % of the image.
double AutoHfovDeg(const Eigen::Vector3d& position_m, const Eigen::Vector3d& look_at_m,
                   int width_px, int height_px);

// The pixels of `pitch` in `camera`: one per frame whose mid-exposure time
// lies in [release_time_s, end_time_s], with independent Gaussian noise of
// sigma `noise_px` per coordinate drawn from the stream keyed by `key`
// (reproducible, independent of threads), dropped when outside the image or
// behind the camera.
std::vector<TimedPixel> ObservePitch(const StudyPitch& pitch, const Camera& camera, double noise_px,
                                     uint64_t key);

// One pitch seen by one side of one configuration.
struct PlaneStudyRecord {
  int play = 0;
  int config = 0;
  int side = 0;  // 0 = the camera as given, 1 = its mirror
  int observations = 0;
  double truth_mph = 0;
  // Estimate - truth, mph; NaN when the estimate failed (plane_reason says why).
  double plane_mph = 0;
  double plane_error_mph = 0;
  std::string plane_reason;
  // The two cameras of the configuration fitted together (same value on both
  // sides' records); NaN when the fit failed.
  double multi_error_mph = 0;
  std::string multi_reason;
};

// Mean, sample sd and mean absolute value of the finite values.
struct ErrorStats {
  int n = 0;
  double mean = 0, sd = 0, mae = 0;
};
ErrorStats ComputeErrorStats(const std::vector<double>& values);

struct PlaneStudySide {
  Eigen::Vector3d camera_m = Eigen::Vector3d::Zero();
  std::string side_name;  // "third_base" (x < 0) or "first_base" (x > 0)
  // Horizontal distance from the camera to the speed plane; the depression
  // angle of the line of sight to the middle of the pitch (0, 9.4, 1.2) and
  // its horizontal angle from the plane's normal.
  double plane_distance_m = 0;
  double depression_deg = 0;
  double azimuth_from_normal_deg = 0;
  double hfov_deg = 0;
  ErrorStats plane, plane_rhp, plane_lhp;
  int plane_failures = 0;
  // Least-squares line plane_error = intercept + slope * release_x (NaN with
  // fewer than 3 points or one release x).
  double slope_mph_per_m = 0;
  double intercept_mph = 0;
  // plane_offset_m that makes the mean plane error over the plays zero (NaN
  // when the mean does not change sign over the search range; shift_reason).
  double shift_m = 0;
  double mean_error_at_shift_mph = 0;
  std::string shift_reason;
  // The same over the right-handers' and the left-handers' plays alone (NaN
  // when there are none or no sign change).
  double shift_rhp_m = 0;
  double shift_lhp_m = 0;
};

struct PlaneStudyConfigResult {
  PlaneStudyConfig config;  // hfov resolved
  PlaneStudySide sides[2];
  ErrorStats multi;
  int multi_failures = 0;
};

struct PlaneStudyResult {
  std::vector<PlaneStudyRecord> records;  // play-major, then config, then side
  std::vector<PlaneStudyConfigResult> configs;
};

// Runs the study: every pitch through every configuration's two cameras
// (EstimatePlaneSpeed with the true release time; FitPitchFx of both cameras'
// observations with the true release time), the statistics per side and the
// corrective plane shift per side by bisection on the mean plane error. The
// work runs in parallel (TBB); the result does not depend on the thread
// count. Throws InputError when options are invalid.
PlaneStudyResult RunPlaneStudy(const std::vector<StudyPitch>& pitches,
                               const PlaneStudyOptions& options);

// The plane_offset_m in [lo, hi] at which mean_error (monotone or not) is
// zero, by bisection to `tolerance_m`; NaN when mean_error(lo) and
// mean_error(hi) have the same sign or one is not finite.
double FindPlaneShift(const std::function<double(double)>& mean_error, double lo, double hi,
                      double tolerance_m);

// study.json (legotracker.plane_study/1), the per-play CSV and the table.
nlohmann::json PlaneStudyJson(const PlaneStudyResult& result,
                              const std::vector<StudyPitch>& pitches,
                              const PlaneStudyOptions& options);
std::string PlaneStudyCsv(const PlaneStudyResult& result, const std::vector<StudyPitch>& pitches);
std::string PlaneStudyTable(const PlaneStudyResult& result);

}  // namespace lego
