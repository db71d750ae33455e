#include "tracker/players/bat_tracker.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "tracker/core/input_error.h"
#include "tracker/core/option_check.h"

namespace lego {

namespace {

// The highest-scoring detection of `category` with score >= min_score per
// frame.
std::map<int, const Detection*> BestPerFrame(const std::vector<Detection>& detections,
                                             const std::string& category, double min_score) {
  std::map<int, const Detection*> best;
  for (const Detection& d : detections) {
    if (d.category != category || d.score < min_score) continue;
    auto [it, inserted] = best.emplace(d.frame, &d);
    if (!inserted && d.score > it->second->score) it->second = &d;
  }
  return best;
}

PixelBox Union(const PixelBox& a, const PixelBox& b) {
  return {std::min(a.left, b.left), std::min(a.top, b.top), std::max(a.right, b.right),
          std::max(a.bottom, b.bottom)};
}

// Gaps between two boxes along x and y (0 when they overlap on that axis).
bool WithinGap(const PixelBox& a, const PixelBox& b, double gap) {
  const double gx = std::max({0.0, b.left - a.right, a.left - b.right});
  const double gy = std::max({0.0, b.top - a.bottom, a.top - b.bottom});
  return gx <= gap && gy <= gap;
}

// Boxes of the candidates with every pair within `gap` merged (transitively).
std::vector<PixelBox> MergedBoxes(const std::vector<MotionCandidate>& candidates, double gap) {
  const int n = static_cast<int>(candidates.size());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  std::vector<PixelBox> boxes(n);
  for (int i = 0; i < n; ++i) boxes[i] = MotionCandidateBox(candidates[i]);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (WithinGap(boxes[i], boxes[j], gap)) parent[find(i)] = find(j);
    }
  }
  std::map<int, PixelBox> merged;
  for (int i = 0; i < n; ++i) {
    auto [it, inserted] = merged.emplace(find(i), boxes[i]);
    if (!inserted) it->second = Union(it->second, boxes[i]);
  }
  std::vector<PixelBox> out;
  for (const auto& [root, box] : merged) out.push_back(box);
  return out;
}

// The mean of the batter's found wrists at `frame`, if any.
std::optional<Eigen::Vector2d> WristsAt(const BodyJointSeries& batter, int frame) {
  const int i = SeriesIndex(batter, frame);
  if (i < 0) return std::nullopt;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int n = 0;
  for (CocoJoint j : {CocoJoint::kRightWrist, CocoJoint::kLeftWrist}) {
    const int slot = BodyJointSlot(j);
    if (batter.valid[i][slot]) {
      sum += batter.px[i][slot];
      ++n;
    }
  }
  if (n == 0) return std::nullopt;
  return sum / n;
}

double Diagonal(const PixelBox& b) { return std::hypot(b.Width(), b.Height()); }

}  // namespace

void BatTrackerOptions::Check() const {
  const OptionCheck require("BatTrackerOptions");
  require(std::isfinite(min_score) && min_score >= 0 && min_score <= 1, "min_score",
          fmt::format("in [0, 1], got {:f}", min_score));
  require(!bat_category.empty(), "bat_category", "non-empty");
  require(std::isfinite(fmoc_min_level) && fmoc_min_level >= 0 && fmoc_min_level < 255,
          "fmoc_min_level", fmt::format("in [0, 255), got {:f}", fmoc_min_level));
  require(!glove_category.empty(), "glove_category", "non-empty");
  require(std::isfinite(max_dist_bat_lengths) && max_dist_bat_lengths > 0, "max_dist_bat_lengths",
          fmt::format("finite and > 0, got {:f}", max_dist_bat_lengths));
  require(std::isfinite(merge_gap_bat_lengths) && merge_gap_bat_lengths >= 0,
          "merge_gap_bat_lengths", fmt::format("finite and >= 0, got {:f}", merge_gap_bat_lengths));
  require(max_lost_frames >= -1, "max_lost_frames", fmt::format(">= -1, got {}", max_lost_frames));
  require(glove_max_gap_frames >= -1, "glove_max_gap_frames",
          fmt::format(">= -1, got {}", glove_max_gap_frames));
  require(min_area_px >= 1, "min_area_px", fmt::format(">= 1, got {}", min_area_px));
  require(reference_width_px >= 1, "reference_width_px",
          fmt::format(">= 1, got {}", reference_width_px));
  require(std::isfinite(min_area_bat_lengths_sq) && min_area_bat_lengths_sq >= 0,
          "min_area_bat_lengths_sq",
          fmt::format("finite and >= 0, got {:f}", min_area_bat_lengths_sq));
  require(reference_height_px >= 1, "reference_height_px",
          fmt::format(">= 1, got {}", reference_height_px));
}

double BatLengthPx(const std::vector<Detection>& detections, const BatTrackerOptions& options) {
  options.Check();
  double length = 0;
  for (const auto& [frame, d] : BestPerFrame(detections, options.bat_category, options.min_score)) {
    length = std::max(length, Diagonal(d->box));
  }
  return length;
}

FmocOptions BatFmocOptions(const BatTrackerOptions& options, cv::Size image_size,
                           double bat_length_px) {
  options.Check();
  if (image_size.width < 1 || image_size.height < 1) {
    throw InputError(
        "BatFmocOptions(image_size)",
        fmt::format("must be at least 1x1, got {}x{}", image_size.width, image_size.height));
  }
  FmocOptions out;
  out.min_level = options.fmoc_min_level;
  const double ratio =
      static_cast<double>(image_size.width) * image_size.height /
      (static_cast<double>(options.reference_width_px) * options.reference_height_px);
  out.min_area_px = static_cast<int>(std::max<long>(1, std::lround(options.min_area_px * ratio)));
  if (options.min_area_bat_lengths_sq > 0 && std::isfinite(bat_length_px) && bat_length_px > 0) {
    out.min_area_px = static_cast<int>(std::max<long>(
        1, std::lround(options.min_area_bat_lengths_sq * bat_length_px * bat_length_px)));
  }
  return out;
}

PixelBox MotionCandidateBox(const MotionCandidate& c) {
  return {static_cast<double>(c.box.x), static_cast<double>(c.box.y),
          static_cast<double>(c.box.x + std::max(1, c.box.width) - 1),
          static_cast<double>(c.box.y + std::max(1, c.box.height) - 1)};
}

BatEnds BatEndsFromBox(const PixelBox& box, const Eigen::Vector2d& wrists) {
  const Eigen::Vector2d corners[4] = {
      {box.left, box.top}, {box.right, box.top}, {box.right, box.bottom}, {box.left, box.bottom}};
  int nearest = 0;
  for (int i = 1; i < 4; ++i) {
    if ((corners[i] - wrists).squaredNorm() < (corners[nearest] - wrists).squaredNorm()) {
      nearest = i;
    }
  }
  BatEnds ends;
  ends.base_px = corners[nearest];
  ends.tip_px = corners[(nearest + 2) % 4];
  return ends;
}

BatTrack TrackBat(const std::vector<std::vector<MotionCandidate>>& candidates_per_frame,
                  const std::vector<Detection>& detections, const BodyJointSeries& batter,
                  const BatTrackerOptions& options) {
  options.Check();
  CheckBodyJointSeries(batter, "TrackBat(batter)");
  for (size_t t = 0; t < candidates_per_frame.size(); ++t) {
    for (const MotionCandidate& c : candidates_per_frame[t]) {
      if (c.frame != static_cast<int>(t)) {
        throw InputError(fmt::format("TrackBat(candidates_per_frame[{}])", t),
                         fmt::format("expected candidates of frame {}, got frame {}", t, c.frame));
      }
    }
  }

  BatTrack track;
  const std::map<int, const Detection*> bats =
      BestPerFrame(detections, options.bat_category, options.min_score);
  for (const auto& [frame, d] : bats)
    track.bat_length_px = std::max(track.bat_length_px, Diagonal(d->box));
  track.max_dist_px = options.max_dist_bat_lengths * track.bat_length_px;
  const double merge_gap = options.merge_gap_bat_lengths * track.bat_length_px;

  std::optional<PixelBox> last;  // the reference bat box
  int lost = 0;
  const int frames = static_cast<int>(candidates_per_frame.size());
  for (int t = 0; t < frames; ++t) {
    const auto det = bats.find(t);
    const bool have_det = det != bats.end();
    std::optional<BatObservation> obs;
    auto from_detection = [&] {
      BatObservation o;
      o.frame = t;
      o.source = BatObservation::Source::kDetector;
      o.box = det->second->box;
      o.score = det->second->score;
      return o;
    };
    if (have_det && (options.prefer_detections || !last)) obs = from_detection();
    if (!obs && last) {
      double best = track.max_dist_px;
      const Eigen::Vector2d ref = last->Centre();
      for (const PixelBox& box : MergedBoxes(candidates_per_frame[t], merge_gap)) {
        const double d = (box.Centre() - ref).norm();
        if (d < best) {
          best = d;
          BatObservation o;
          o.frame = t;
          o.source = BatObservation::Source::kMotion;
          o.box = box;
          obs = o;
        }
      }
    }
    if (!obs && have_det) obs = from_detection();
    if (!obs) {
      ++lost;
      if (options.max_lost_frames >= 0 && lost > options.max_lost_frames) last.reset();
      continue;
    }
    lost = 0;
    last = obs->box;
    if (const auto w = WristsAt(batter, t)) {
      obs->ends = BatEndsFromBox(obs->box, *w);
      if (obs->source == BatObservation::Source::kMotion && options.motion_base_at_wrists) {
        obs->ends->base_px = *w;
      }
    }
    track.points.push_back(*obs);
  }
  return track;
}

std::vector<GloveObservation> TrackGlove(const std::vector<Detection>& detections,
                                         const BatTrackerOptions& options) {
  options.Check();
  const std::map<int, const Detection*> gloves =
      BestPerFrame(detections, options.glove_category, options.min_score);
  std::vector<GloveObservation> out;
  auto observe = [&](int frame, const PixelBox& box, bool interpolated) {
    GloveObservation g;
    g.frame = frame;
    g.box = box;
    g.centre_px = box.Centre();
    g.interpolated = interpolated;
    out.push_back(g);
  };
  const Detection* prev = nullptr;
  for (const auto& [frame, d] : gloves) {
    if (prev) {
      const int gap = frame - prev->frame - 1;
      if (options.glove_max_gap_frames < 0 || gap <= options.glove_max_gap_frames) {
        const PixelBox& a = prev->box;
        const PixelBox& b = d->box;
        for (int f = prev->frame + 1; f < frame; ++f) {
          const double s = static_cast<double>(f - prev->frame) / (frame - prev->frame);
          observe(f,
                  {a.left + s * (b.left - a.left), a.top + s * (b.top - a.top),
                   a.right + s * (b.right - a.right), a.bottom + s * (b.bottom - a.bottom)},
                  true);
        }
      }
    }
    observe(frame, d->box, false);
    prev = d;
  }
  return out;
}

}  // namespace lego
