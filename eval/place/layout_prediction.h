#pragma once

#include <Eigen/Core>
#include <functional>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "eval/place/placement_spec.h"
#include "tracker/core/pitchfx_model.h"

namespace lego {

// One sampled play, as `place` needs it: the true pitch and what the fit's
// answers are differentiated against.
struct PlacementPlay {
  nlohmann::json scene;  // the concrete scene of the draw
  std::string source;    // family and draw, for messages
  double release_time_s = 0;
  double flight_end_s = 0;  // the ball stops being the pitch in flight (caught or hit)
  double true_release_speed_mps = 0;
  Eigen::Vector2d true_plate_m = Eigen::Vector2d::Zero();  // (x, z) at the plate front
  std::string pitcher_hand;                                // "R" / "L"
  // True ball positions every kPathStepS from release to flight_end_s (for
  // the model bias of the constant-acceleration fit).
  std::vector<double> path_times_s;
  std::vector<Eigen::Vector3d> path_m;
  // The constant-acceleration trajectory the errors are linearized about
  // (fit to the whole true flight), and the derivatives of the fit's answers
  // with respect to its 9 parameters (p0, v0, a with t0 fixed): the release
  // speed at release_y (m/s) and the plate crossing (x, z) in metres.
  PitchFx9 linearization;
  Eigen::Matrix<double, 1, 9> d_release_speed = Eigen::Matrix<double, 1, 9>::Zero();
  Eigen::Matrix<double, 2, 9> d_plate = Eigen::Matrix<double, 2, 9>::Zero();
  static constexpr double kPathStepS = 0.002;
};

// What one candidate block sees of one play.
struct CandidateView {
  // Expected information of the fit's 9 parameters from this block:
  // sum over its frames with the ball in flight, in the image and not hidden
  // (Embree rays against the stadium and the people) of
  // detect_share / sigma^2 * J^T J, J the 2x9 derivative of the pixel.
  Eigen::Matrix<double, 9, 9> information = Eigen::Matrix<double, 9, 9>::Zero();
  int flight_frames = 0;   // frames of the flight (whole exposure in it)
  int visible_frames = 0;  // of those: ball centre in the image and not hidden
  double expected_detections = 0;
  // First and last visible frame's mid-exposure time (NaN when none).
  double first_visible_s = 0, last_visible_s = 0;
  // Means over the visible frames: image diameter, motion per frame, blur
  // streak (pixels), and the 2D error expected there.
  double mean_diameter_px = 0, mean_motion_px = 0, mean_blur_px = 0, mean_sigma_px = 0;
  // Unit ray from the camera to the ball at mid-flight (zero when not visible then).
  Eigen::Vector3d mid_flight_ray = Eigen::Vector3d::Zero();
  // Share of the pitcher's 12 body joints in view and not hidden, mean over
  // his delivery (first movement to release); the batter's over the pitch
  // (release to the plate crossing + 0.3 s).
  double pitcher_coverage = 0, batter_coverage = 0;
};

// Samples spec.count plays of the family with spec.seed (SampleConcreteScene
// draws 0..count-1) and prepares each. Throws InputError naming the draw when
// a draw does not parse as a scene or its pitch never reaches the plate.
std::vector<PlacementPlay> SamplePlacementPlays(const PlacementSpec& spec, int threads);

// Every candidate of the spec: each mount point of each region with each
// camera model that can frame it (AimedCamera). Needs the stadium of the
// family for heights above the surface.
std::vector<PlacementCandidate> PlacementCandidates(const PlacementSpec& spec);

// views[play][candidate]. Deterministic whatever `threads` is. `progress`
// is called after each play with (done, total).
std::vector<std::vector<CandidateView>> ComputeCandidateViews(
    const PlacementSpec& spec, const std::vector<PlacementPlay>& plays,
    const std::vector<PlacementCandidate>& candidates, int threads,
    const std::function<void(int, int)>& progress = {});

// The predicted errors of one layout (a set of candidates).
struct LayoutPrediction {
  std::vector<int> candidates;
  // Share of the plays on which every block expects min_detections detections.
  double fit_share = 0;
  // Over those plays: RMS of the release-speed error (mph), split into its
  // noise part (from the 2D errors through the fit's covariance) and its
  // model part (the constant-acceleration fit of the true path seen by the
  // layout, at release_y, against the true release speed); the same for the
  // plate crossing (inches, noise only: the fit is exact there).
  double release_speed_rms_mph = 0, release_speed_sd_mph = 0, release_speed_bias_rms_mph = 0;
  double plate_rms_in = 0;
  // Largest angle between two blocks' mid-flight rays, mean over plays (deg).
  double triangulation_angle_deg = 0;
  double pitcher_coverage = 0, batter_coverage = 0;  // best block, mean over plays
  bool feasible = false;
  double objective = 0;  // what the search minimises (infinite when infeasible)
  nlohmann::json ToJson() const;
};

// Combines the candidates' views into the layout's prediction. Predict may
// be called from several threads at once.
class LayoutPredictor {
 public:
  LayoutPredictor(const PlacementSpec& spec, const std::vector<PlacementPlay>& plays,
                  const std::vector<std::vector<CandidateView>>& views);
  LayoutPrediction Predict(const std::vector<int>& layout) const;

 private:
  double ModelBias(int play, double t_first, double t_last) const;
  const PlacementSpec& spec_;
  const std::vector<PlacementPlay>& plays_;
  const std::vector<std::vector<CandidateView>>& views_;
  mutable std::mutex bias_mutex_;
  mutable std::map<std::tuple<int, long, long>, double> bias_cache_;
};

}  // namespace lego
