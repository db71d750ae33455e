#pragma once

// How the batter's run toward first base shows in a calibrated block's image.
// The paper thresholds the joints' image x motion, which suits a camera that
// sees the run sideways. A camera near the first-base line sees the runner
// come toward it: his image moves little sideways (and partly downward), so a
// fixed share of a body height is reached only after metres of running. With
// the camera known, the displacement is measured along the run's own image
// direction and converted to the image length the same metres would have
// across the view, so one threshold means the same distance run in every
// block.

#include <Eigen/Core>
#include <optional>

#include "tracker/core/camera.h"
#include "tracker/core/field_geometry.h"
#include "tracker/players/body_joint_series.h"

namespace lego {

// The run's image geometry at the batter's stance.
struct BatterRunView {
  // Ground point under the batter's ankles (world, z = 0).
  Eigen::Vector3d stance_m = Eigen::Vector3d::Zero();
  // Unit image direction in which a point at the batter's hip height moves
  // when he runs toward first base.
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();
  // Image length (px) of one metre of that run, foreshortened.
  double px_per_m_along_run = 0;
  // Image length (px) of one vertical metre at the batter: the scale of a
  // motion across the view at his depth.
  double px_per_m_upright = 0;
};

// Options of BatterRunViewFromCamera.
struct BatterRunViewOptions {
  // The stance is the median ankle pixel over the series' first this many
  // seconds (> 0): before the pitch the batter stands in the box.
  double stance_seconds = 0.5;
  // Height of the ankle joint above the ground (m, >= 0): the ankle ray is
  // cut at this height. A few centimetres of error move the stance point by
  // well under a metre, which changes the run direction by a few degrees.
  double ankle_height_m = 0.08;
  // Height (m, > 0) at which the run's image direction and scales are taken:
  // about the hips, the middle of the joints whose median is measured.
  double measure_height_m = 0.9;
  // A run whose image is shorter than this share of a move across the view
  // (px_per_m_along_run / px_per_m_upright, in (0, 1]) is refused: seen this
  // head-on, pose noise along it is magnified too much to be useful.
  double min_foreshortening = 0.15;

  // Throws lego::InputError naming the field and the broken constraint.
  void Check() const;
};

// The run view of `batter` in `camera`, or nullopt when the series has no
// found ankle in its first stance_seconds, the ankle ray does not meet the
// ground in front of the camera, a measured point projects behind it, or
// the run is foreshortened below min_foreshortening.
std::optional<BatterRunView> BatterRunViewFromCamera(const Camera& camera,
                                                     const BodyJointSeries& batter,
                                                     const BatterRunViewOptions& options = {});

}  // namespace lego
