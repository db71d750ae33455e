#pragma once

// Small settings and geometry queries shared by the renderer's tests
// (renderer_test, camera_effects_test, stadium_lighting_test). Test-only.

#include <limits>
#include <opencv2/core.hpp>

#include "sim/render/renderer.h"
#include "sim/scene/stadium_geometry.h"

namespace lego::test {

// Sum over channels of |a - b| per pixel (CV_32FC1).
inline cv::Mat AbsDiff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  cv::Mat f;
  d.convertTo(f, CV_32FC3);
  cv::Mat channels[3];
  cv::split(f, channels);
  return channels[0] + channels[1] + channels[2];
}

// Every time sample cast (no adaptive time sampling,
// RenderOptions::motion_px_per_time_sample = 0) and, with jitter, the
// background cast per frame: the fast path then equals the reference byte
// for byte.
inline RenderOptions ExactTimeSampling(int num_threads = -1) {
  RenderOptions ro;
  ro.motion_px_per_time_sample = 0;
  ro.exact_jitter_background = true;
  ro.num_threads = num_threads;
  return ro;
}

// Default stadium whose movers cast no shadows, for tests of the movers' own
// pixels against the background (stadium_lighting_test tests the shadows).
inline StadiumOptions NoMoverShadows() {
  StadiumOptions o;
  o.mover_shadows = false;
  return o;
}

// Topmost upward-facing triangle of the mesh containing (x, y) among those
// whose first vertex lies at most max_z high (brute force); -1 when none.
inline int TopTriangleAt(const StadiumMesh& mesh, double x, double y,
                         double max_z = std::numeric_limits<double>::infinity()) {
  int best = -1;
  double best_z = -1e9;
  for (int i = 0; i < mesh.NumTriangles(); ++i) {
    if (mesh.normal[i].z() < 0.99f) continue;
    const Eigen::Vector3f& a = mesh.vertices[mesh.triangles[i][0]];
    const Eigen::Vector3f& b = mesh.vertices[mesh.triangles[i][1]];
    const Eigen::Vector3f& c = mesh.vertices[mesh.triangles[i][2]];
    if (a.z() > max_z) continue;
    auto edge = [&](const Eigen::Vector3f& p, const Eigen::Vector3f& q) {
      return (q.x() - p.x()) * (y - p.y()) - (q.y() - p.y()) * (x - p.x());
    };
    const double e0 = edge(a, b), e1 = edge(b, c), e2 = edge(c, a);
    const bool inside = (e0 >= 0 && e1 >= 0 && e2 >= 0) || (e0 <= 0 && e1 <= 0 && e2 <= 0);
    if (inside && a.z() > best_z) {
      best_z = a.z();
      best = i;
    }
  }
  return best;
}

}  // namespace lego::test
