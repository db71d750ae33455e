#include "tracker/pipeline/world_leg_height.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "tracker/core/input_error.h"
#include "tracker/core/option_check.h"
#include "tracker/fit3d/triangulation.h"

namespace lego {

void WorldLegHeightOptions::Check() const {
  const OptionCheck require("WorldLegHeightOptions");
  require(std::isfinite(min_ray_angle_deg) && min_ray_angle_deg > 0 && min_ray_angle_deg < 90,
          "min_ray_angle_deg", fmt::format("in (0, 90), got {:f}", min_ray_angle_deg));
  require(std::isfinite(min_valid_share) && min_valid_share > 0 && min_valid_share <= 1,
          "min_valid_share", fmt::format("in (0, 1], got {:f}", min_valid_share));
}

namespace {

constexpr int kLegSlots[] = {
    BodyJointSlot(CocoJoint::kLeftKnee), BodyJointSlot(CocoJoint::kRightKnee),
    BodyJointSlot(CocoJoint::kLeftAnkle), BodyJointSlot(CocoJoint::kRightAnkle)};

// The joint's pixel in `view` at scene time t, interpolated between the two
// frames whose mid-exposures (row 0) bracket t; nullopt outside its span or
// where either is invalid.
std::optional<Eigen::Vector2d> PixelAt(const PlayerView& view, int slot, double t) {
  const Camera& cam = *view.camera;
  const JointTrajectory& j = *view.joints;
  const double u = (t - cam.FrameMidTime(0)) * cam.fps - j.first_frame;
  const int i = static_cast<int>(std::floor(u));
  if (i < 0 || i + 1 >= j.NumFrames()) return std::nullopt;
  if (!j.valid[i][slot] || !j.valid[i + 1][slot]) return std::nullopt;
  const double w = u - i;
  return (1 - w) * j.px[i][slot] + w * j.px[i + 1][slot];
}

}  // namespace

std::optional<BodyJointSeries> WorldLegHeightSeries(const std::vector<PlayerView>& views,
                                                    size_t target,
                                                    const WorldLegHeightOptions& options) {
  options.Check();
  if (target >= views.size()) {
    throw InputError("WorldLegHeightSeries: target",
                     fmt::format("must index views ({}), got {}", views.size(), target));
  }
  auto usable = [](const PlayerView& v) {
    return v.camera && v.joints && v.joints->NumFrames() > 0 && v.camera->fps > 0;
  };
  if (!usable(views[target])) return std::nullopt;
  int others = 0;
  for (size_t v = 0; v < views.size(); ++v) others += (v != target && usable(views[v])) ? 1 : 0;
  if (others == 0) return std::nullopt;

  const PlayerView& me = views[target];
  BodyJointSeries out;
  out.fps = me.joints->fps;
  out.first_frame = me.joints->first_frame;
  const int n = me.joints->NumFrames();
  std::array<Eigen::Vector2d, 12> zero;
  zero.fill(Eigen::Vector2d::Zero());
  out.px.assign(n, zero);
  out.valid.assign(n, {});
  TriangulationOptions tri;
  int complete = 0;
  for (int i = 0; i < n; ++i) {
    const int frame = out.first_frame + i;
    int found = 0;
    for (int slot : kLegSlots) {
      if (!me.joints->valid[i][slot]) continue;
      const Eigen::Vector2d px = me.joints->px[i][slot];
      const double t = me.camera->PixelMidTime(frame, px);
      std::vector<Ray3d> rays = {me.camera->RayThroughPixel(px)};
      for (size_t v = 0; v < views.size(); ++v) {
        if (v == target || !usable(views[v])) continue;
        if (const auto other = PixelAt(views[v], slot, t)) {
          const Ray3d r = views[v].camera->RayThroughPixel(*other);
          if (LineAngleDeg(rays.front().direction, r.direction) >= options.min_ray_angle_deg) {
            rays.push_back(r);
          }
        }
      }
      if (rays.size() < 2) continue;
      const TriangulatedPoint p = TriangulateRays(rays, tri);
      if (!p.ok || !p.point_m.allFinite()) continue;
      out.px[i][slot] = Eigen::Vector2d(0, -1000 * p.point_m.z());
      out.valid[i][slot] = true;
      ++found;
    }
    complete += found == 4 ? 1 : 0;
  }
  if (complete < options.min_valid_share * n) return std::nullopt;
  return out;
}

}  // namespace lego
