#include "tracker/players/body_joint_series.h"

#include <fmt/format.h>

#include <algorithm>

#include "tracker/core/input_error.h"

namespace lego {

void CheckBodyJointSeries(const BodyJointSeries& series, const std::string& where) {
  if (!std::isfinite(series.fps) || series.fps <= 0) {
    throw InputError(where + ".fps", fmt::format("must be finite and > 0, got {:f}", series.fps));
  }
  if (series.px.size() != series.valid.size()) {
    throw InputError(where + ".valid", fmt::format("must have one entry per px entry ({}), got {}",
                                                   series.px.size(), series.valid.size()));
  }
  for (size_t i = 0; i < series.px.size(); ++i) {
    for (int j = 0; j < 12; ++j) {
      if (series.valid[i][j] && !series.px[i][j].allFinite()) {
        throw InputError(fmt::format("{}.px[{}][{}]", where, i, j),
                         "a valid joint must have a finite pixel");
      }
    }
  }
}

std::optional<double> LegHeightY(const BodyJointSeries& series, int index, LegHeight mode) {
  constexpr int kKnee[2] = {BodyJointSlot(CocoJoint::kRightKnee),
                            BodyJointSlot(CocoJoint::kLeftKnee)};
  constexpr int kAnkle[2] = {BodyJointSlot(CocoJoint::kRightAnkle),
                             BodyJointSlot(CocoJoint::kLeftAnkle)};
  const auto& px = series.px[index];
  const auto& ok = series.valid[index];
  std::optional<double> leg[2];
  for (int s = 0; s < 2; ++s) {
    if (ok[kKnee[s]] && ok[kAnkle[s]]) leg[s] = 0.5 * (px[kKnee[s]].y() + px[kAnkle[s]].y());
  }
  if (mode == LegHeight::kMeanOfBothLegs) {
    if (!leg[0] || !leg[1]) return std::nullopt;
    return 0.5 * (*leg[0] + *leg[1]);
  }
  if (leg[0] && leg[1]) return std::min(*leg[0], *leg[1]);
  if (leg[0]) return leg[0];
  return leg[1];
}

}  // namespace lego
