#pragma once
// The moving shapes a play is made of (the ball, people, bat, glove), as the
// people and the renderer share them.

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace lego {

// One capsule of a moving body: the ball of radius radius_a_m about a, the
// ball of radius_b_m about b and the cone between them whose radius goes
// linearly from one to the other (for equal radii exactly the capsule; a
// sphere when a == b). World frame, metres.
struct CapsuleSegment {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double radius_a_m = 0.05;
  double radius_b_m = 0.05;
};

// A sphere that moves during exposures (the ball). position_m(t) (scene clock,
// seconds; called on the calling thread only) is sampled at the renderer's
// kMotionTimeSteps inside each frame's exposure union and linearly
// interpolated between them; it is shaded like the field (sun + sky, the sun
// hidden where the static field shadows it) and casts a shadow on the
// ground-level field (StadiumOptions::mover_shadows).
struct MovingSphere {
  std::function<Eigen::Vector3d(double t_s)> position_m;
  double radius_m = 0.0366;
  Eigen::Vector3f albedo{0.85f, 0.85f, 0.82f};
  int instance_id = 0;  // for ID buffers and ground truth; not used for shading
};

// A person, a bat or a glove: a set of capsules that move during exposures.
// segments_at(t) (scene clock, seconds; called on the calling thread only)
// must return the same number of segments in the same order at every t; each
// segment's end points and radii are sampled at the renderer's kMotionTimeSteps
// inside each frame's exposure union and linearly interpolated between them.
// Shaded like the field (sun + sky, the sun hidden where the static field
// shadows it: one shadow ray per spatial sample, at its first mover hit),
// with Embree's surface normal; casts a shadow on the ground-level field like
// a MovingSphere.
// The renderer throws lego::InputError naming MovingBody[i] when segments_at
// is unset, changes its segment count, gives a radius <= 0 or a non-finite
// value, or when albedo has neither 1 nor one entry per segment.
struct MovingBody {
  std::function<std::vector<CapsuleSegment>(double t_s)> segments_at;
  // Linear-RGB albedo per segment, in segment order; a single entry colours
  // every segment.
  std::vector<Eigen::Vector3f> albedo{Eigen::Vector3f(0.6f, 0.6f, 0.6f)};
  int instance_id = 0;  // for ID buffers and ground truth; not used for shading
};

}  // namespace lego
