#include "sim/truth/image_leg_peak.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tracker/core/event_names.h"
#include "tracker/core/roles.h"

namespace lego {
namespace {

constexpr CocoJoint kLegJoints[4] = {CocoJoint::kRightKnee, CocoJoint::kRightAnkle,
                                     CocoJoint::kLeftKnee, CocoJoint::kLeftAnkle};

}  // namespace

std::optional<double> MeanLegImageY(const PersonFrameTruth& person) {
  double sum = 0;
  for (CocoJoint j : kLegJoints) {
    const double y = person.joints_px[static_cast<int>(j)].y();
    if (!std::isfinite(y)) return std::nullopt;
    sum += y;
  }
  return sum / 4;
}

ImageLegPeakTruth FindImageLegPeak(const BlockTruth& block, const std::string& role,
                                   int first_frame, int last_frame) {
  ImageLegPeakTruth out;
  const int lo = std::max(0, first_frame);
  const int hi = std::min(static_cast<int>(block.frames.size()) - 1, last_frame);
  double best = std::numeric_limits<double>::infinity();
  const PersonFrameTruth* at_peak = nullptr;
  for (int n = lo; n <= hi; ++n) {
    const PersonFrameTruth* p = RoleIn(block.frames[n], role);
    if (!p) continue;
    const std::optional<double> y = MeanLegImageY(*p);
    if (y && *y < best) {
      best = *y;
      out.frame = n;
      at_peak = p;
    }
  }
  if (!out.frame) return out;
  if (*out.frame == lo || *out.frame == hi) {
    out.status = ImageLegPeakTruth::Status::kPeakAtWindowEdge;
    return out;
  }
  for (CocoJoint j : kLegJoints) {
    if (!at_peak->in_image[static_cast<int>(j)]) {
      out.status = ImageLegPeakTruth::Status::kLegsOutOfView;
      return out;
    }
  }
  out.status = ImageLegPeakTruth::Status::kScorable;
  return out;
}

ImageLegPeakTruth PitcherImageLegPeak(const Truth& truth, size_t block_index) {
  if (block_index >= truth.blocks.size()) return {};
  const std::optional<int> start =
      EventFrame(truth, block_index, EventName(Event::kPitcherFirstMovement));
  const std::optional<int> plant =
      EventFrame(truth, block_index, EventName(Event::kPitcherFootPlant));
  if (!start || !plant) return {};
  return FindImageLegPeak(truth.blocks[block_index], RoleName(Role::kPitcher), *start, *plant);
}

}  // namespace lego
