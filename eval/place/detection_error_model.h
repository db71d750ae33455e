#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/truth/truth_records.h"
#include "tracker/ball/gbcv.h"

namespace lego {

// How well the tracker finds the ball in one block's frame, as a function of
// what a camera makes of the ball there: its image radius and the length of
// its blur streak (pixels). Measured from renders (`legotracker
// detection-errors`), used by `place` to predict a layout's 3D error without
// rendering ("legotracker.detection_error_model/1", docs/formats.md).
//
// The table is binned on both axes; each cell holds what the real tracker
// did on the frames that fell into it:
// - detect_share: detections within the scoring distance of the true streak
//   (true positives) over the frames where the ball was visible in flight;
// - sigma_px: the per-axis standard deviation of those detections about the
//   true mid-exposure centre, sqrt(mean |e|^2 / 2) (what the fit's residuals are).
// A cell with fewer than min_samples frames borrows from its nearest cell
// that has them (by bin distance, ties to the smaller blur, then the smaller
// radius): its detect_share, and its sigma_px when it has detections, else
// the nearest such cell's. A cell of many frames without a detection answers
// a share of 0. So a lookup always answers.
struct DetectionErrorModel {
  // Bin edges, increasing; a value v falls into bin i when edges[i] <= v <
  // edges[i + 1], values beyond the last edge into the last bin.
  std::vector<double> radius_edges_px{0, 1, 1.5, 2, 3, 4.5, 7};
  std::vector<double> blur_edges_px{0, 2, 4, 8, 16, 32, 64};
  struct Cell {
    int frames = 0;      // frames with the ball visible in flight
    int detections = 0;  // true positives among them
    double sigma_px = 0;
    double detect_share = 0;
  };
  // [radius bin][blur bin].
  std::vector<std::vector<Cell>> cells;
  int min_samples = 20;
  // Where the measurement came from (set files, plays), for the record.
  nlohmann::json provenance = nlohmann::json::object();

  // What the tracker is expected to do on a ball of this image radius and blur.
  struct Expectation {
    double sigma_px = 0;
    double detect_share = 0;
  };
  Expectation Lookup(double radius_px, double blur_px) const;

  nlohmann::json ToJson() const;
  // Throws InputError naming `file` and the JSON path of a bad field.
  static DetectionErrorModel FromJson(const nlohmann::json& doc, const std::string& file);
  // Throws InputError when the edges are not increasing from 0, the cells do
  // not match them, or no cell has min_samples frames.
  void Check() const;
};

// One frame of one block where the ball was visible in flight, and what the
// tracker made of it.
struct DetectionSample {
  double radius_px = 0;
  double blur_px = 0;
  bool detected = false;
  Eigen::Vector2d error_px = Eigen::Vector2d::Zero();  // detection - true centre, when detected
};

// The samples of one block: every frame whose ball was in flight for the
// whole exposure, centred in the image and at least `min_visible_share`
// visible (the ball scoring's positives); a detection of that frame counts
// when it lies within `max_distance_px` of the true streak (the scoring's
// true positives, so a wrong track is a miss, not a huge error).
std::vector<DetectionSample> DetectionSamplesOfBlock(const BlockTruth& truth,
                                                     const BallTrack2d& track,
                                                     double max_distance_px,
                                                     double min_visible_share);

// Bins the samples into `bins`' edges (its cells are replaced).
DetectionErrorModel FitDetectionErrorModel(const std::vector<DetectionSample>& samples,
                                           DetectionErrorModel bins);

// The model shipped in scenes/place/detection_error_model.json, compiled in.
const DetectionErrorModel& DefaultDetectionErrorModel();

}  // namespace lego
