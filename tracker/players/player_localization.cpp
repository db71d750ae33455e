#include "tracker/players/player_localization.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "tracker/core/input_error.h"
#include "tracker/core/option_check.h"

namespace lego {
namespace {

// `box` widened about its centre to at least min_aspect times its height.
PixelBox AtLeastAspect(const PixelBox& box, double min_aspect) {
  const double width = min_aspect * box.Height();
  if (!(box.Width() < width)) return box;
  const double cx = 0.5 * (box.left + box.right);
  PixelBox out = box;
  out.left = cx - 0.5 * width;
  out.right = cx + 0.5 * width;
  return out;
}

// IoU of the two boxes, each widened to options.iou_min_aspect first.
double LocalizationIou(const PixelBox& a, const PixelBox& b, const LocalizationOptions& options) {
  return IntersectionOverUnion(AtLeastAspect(a, options.iou_min_aspect),
                               AtLeastAspect(b, options.iou_min_aspect));
}

// The re-acquisition fallback (LocalizationOptions::reacquire_min_cover):
// fills `out` when exactly one person's box covers enough of `previous` and
// is enough larger; marks it ambiguous when several do.
void Reacquire(const PoseFrame& frame, const PixelBox& previous, const LocalizationOptions& options,
               LocalizedFrame* out) {
  const double area = previous.Area();
  if (!(options.reacquire_min_cover > 0) || !(area > 0)) return;
  int found = -1, count = 0;
  PixelBox found_box;
  for (size_t i = 0; i < frame.people.size(); ++i) {
    const std::optional<PixelBox> box = TorsoLegBox(frame.people[i]);
    if (!box) continue;
    const double w = std::min(box->right, previous.right) - std::max(box->left, previous.left);
    const double h = std::min(box->bottom, previous.bottom) - std::max(box->top, previous.top);
    const double cover = (w > 0 && h > 0) ? w * h / area : 0;
    if (cover >= options.reacquire_min_cover &&
        box->Area() >= options.reacquire_min_growth * area) {
      ++count;
      found = static_cast<int>(i);
      found_box = *box;
    }
  }
  if (count > 1) {
    out->miss = LocalizationMiss::kAmbiguous;
  } else if (count == 1) {
    out->miss = LocalizationMiss::kNone;
    out->person_index = found;
    out->pose = frame.people[found];
    out->box = found_box;
    out->iou = LocalizationIou(found_box, previous, options);
  }
}

// Decides frame `frame` against the previous target box.
LocalizedFrame Decide(const PoseFrame& frame, const PixelBox& previous,
                      const LocalizationOptions& options) {
  LocalizedFrame out;
  out.frame = frame.frame;
  const double pad =
      std::max(options.roi_padding_fraction * std::max(previous.Width(), previous.Height()),
               options.roi_min_padding_px);
  const PixelBox roi = previous.Padded(pad);
  int best = -1;
  int ties = 0;
  double best_iou = -1;
  PixelBox best_box;
  int above_max = 0;
  for (size_t i = 0; i < frame.people.size(); ++i) {
    const std::optional<PixelBox> box = TorsoLegBox(frame.people[i]);
    if (!box) continue;
    const Eigen::Vector2d c = box->Centre();
    if (c.x() < roi.left || c.x() > roi.right || c.y() < roi.top || c.y() > roi.bottom) continue;
    ++out.candidates;
    const double iou = LocalizationIou(*box, previous, options);
    if (iou > options.theta_max_iou) ++above_max;
    if (iou > best_iou) {
      best = static_cast<int>(i);
      best_iou = iou;
      best_box = *box;
      ties = 0;
    } else if (iou == best_iou) {
      ++ties;
    }
  }
  if (out.candidates == 0) {
    out.miss = LocalizationMiss::kNoPersonInRoi;
  } else if (above_max > 1) {
    out.miss = LocalizationMiss::kAmbiguous;
  } else if (!(best_iou > options.theta_min_iou)) {
    out.miss = LocalizationMiss::kBelowMinIou;
    out.iou = best_iou;
  } else if (ties > 0 && options.ties_ambiguous) {
    // Two people equally like the target (e.g. a duplicated entry): the list
    // order would decide, and it carries no identity.
    out.miss = LocalizationMiss::kAmbiguous;
  } else {
    out.miss = LocalizationMiss::kNone;
    out.person_index = best;
    out.pose = frame.people[best];
    out.box = best_box;
    out.iou = best_iou;
  }
  if (out.miss == LocalizationMiss::kNoPersonInRoi || out.miss == LocalizationMiss::kBelowMinIou) {
    Reacquire(frame, previous, options, &out);
  }
  return out;
}

}  // namespace

void LocalizationOptions::Check() const {
  const OptionCheck require("LocalizationOptions");
  require(std::isfinite(theta_min_iou) && theta_min_iou >= 0 && theta_min_iou < 1, "theta_min_iou",
          fmt::format("in [0, 1), got {:f}", theta_min_iou));
  require(std::isfinite(theta_max_iou) && theta_max_iou >= theta_min_iou && theta_max_iou <= 1,
          "theta_max_iou",
          fmt::format("in [theta_min_iou ({:f}), 1], got {:f}", theta_min_iou, theta_max_iou));
  require(std::isfinite(roi_padding_fraction) && roi_padding_fraction >= 0, "roi_padding_fraction",
          fmt::format("finite and >= 0, got {:f}", roi_padding_fraction));
  require(std::isfinite(roi_min_padding_px) && roi_min_padding_px >= 0, "roi_min_padding_px",
          fmt::format("finite and >= 0, got {:f}", roi_min_padding_px));
  require(std::isfinite(iou_min_aspect) && iou_min_aspect >= 0 && iou_min_aspect <= 1,
          "iou_min_aspect", fmt::format("in [0, 1], got {:f}", iou_min_aspect));
  require(min_reference_joints >= 2 && min_reference_joints <= 8, "min_reference_joints",
          fmt::format("in [2, 8], got {}", min_reference_joints));
  require(std::isfinite(keep_reference_height) && keep_reference_height >= 0 &&
              keep_reference_height <= 1,
          "keep_reference_height", fmt::format("in [0, 1], got {:f}", keep_reference_height));
  require(
      std::isfinite(reacquire_min_cover) && reacquire_min_cover >= 0 && reacquire_min_cover <= 1,
      "reacquire_min_cover", fmt::format("in [0, 1], got {:f}", reacquire_min_cover));
  require(std::isfinite(reacquire_min_growth) && reacquire_min_growth >= 1, "reacquire_min_growth",
          fmt::format(">= 1, got {:f}", reacquire_min_growth));
}

const char* LocalizationMissName(LocalizationMiss miss) {
  switch (miss) {
    case LocalizationMiss::kNone:
      return "found";
    case LocalizationMiss::kNoPersonInRoi:
      return "no_person_in_roi";
    case LocalizationMiss::kBelowMinIou:
      return "below_min_iou";
    case LocalizationMiss::kAmbiguous:
      return "ambiguous";
  }
  return "?";
}

int LocalizedTrack::NumFound() const {
  return static_cast<int>(std::count_if(frames.begin(), frames.end(),
                                        [](const LocalizedFrame& f) { return f.Found(); }));
}

LocalizedTrack LocalizePlayer(const std::vector<PoseFrame>& poses, const PixelBox& start_box,
                              int start_frame, const LocalizationOptions& options) {
  options.Check();
  const int num_frames = static_cast<int>(poses.size());
  for (int n = 0; n < num_frames; ++n) {
    if (poses[n].frame != n) {
      throw InputError(fmt::format("LocalizePlayer: poses[{}].frame", n),
                       fmt::format("must equal its index {}, got {}", n, poses[n].frame));
    }
  }
  if (start_frame < 0 || start_frame >= num_frames) {
    throw InputError(
        "LocalizePlayer: start_frame",
        fmt::format("must be a frame of the pose input [0, {}), got {}", num_frames, start_frame));
  }
  if (!(start_box.Area() > 0) || !std::isfinite(start_box.Area())) {
    throw InputError("LocalizePlayer: start_box",
                     "must be a finite box with right > left and "
                     "bottom > top");
  }
  LocalizedTrack track;
  track.start_frame = start_frame;
  track.start_box = start_box;
  track.frames.resize(num_frames);

  // The reference for the next frame: the found box when its pose is
  // complete enough; for a partial pose, the previous reference moved
  // sideways to the found box's centre column (a partial pose's height and
  // vertical centre say little, its column follows the player).
  // Returns the found box when it was such a partial pose.
  auto update = [&](const LocalizedFrame& f, PixelBox* previous) -> std::optional<PixelBox> {
    if (!f.Found()) return std::nullopt;
    if (TorsoLegJointCount(f.pose) >= options.min_reference_joints &&
        f.box.Height() >= options.keep_reference_height * previous->Height()) {
      *previous = f.box;
      return std::nullopt;
    }
    const double shift = f.box.Centre().x() - previous->Centre().x();
    previous->left += shift;
    previous->right += shift;
    return f.box;
  };
  // Decides frame n against the reference, then against the previous frame's
  // partial box when that finds no one (match_partial_pose).
  auto decide = [&](int n, const PixelBox& previous, const std::optional<PixelBox>& partial) {
    LocalizedFrame f = Decide(poses[n], previous, options);
    if (!f.Found() && partial && options.match_partial_pose &&
        (f.miss == LocalizationMiss::kNoPersonInRoi || f.miss == LocalizationMiss::kBelowMinIou)) {
      LocalizedFrame g = Decide(poses[n], *partial, options);
      if (g.Found()) return g;
    }
    return f;
  };
  PixelBox previous = start_box;
  std::optional<PixelBox> partial;
  for (int n = start_frame; n < num_frames; ++n) {
    track.frames[n] = decide(n, previous, partial);
    partial = update(track.frames[n], &previous);
  }
  previous = start_box;
  partial = update(track.frames[start_frame], &previous);
  for (int n = start_frame - 1; n >= 0; --n) {
    track.frames[n] = decide(n, previous, partial);
    partial = update(track.frames[n], &previous);
  }
  return track;
}

}  // namespace lego
