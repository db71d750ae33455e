#include "tracker/ball/fmoc.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>
#include <utility>

#include "tracker/core/input_error.h"
#include "tracker/core/option_check.h"

namespace lego {

void FmocOptions::Check() const {
  const OptionCheck require("FmocOptions");
  require(k >= 1, "k", fmt::format(">= 1, got {}", k));
  require(threshold == Threshold::kMeanPlusSqrtStd || threshold == Threshold::kMeanPlusStd ||
              threshold == Threshold::kFixed,
          "threshold", "one of kMeanPlusSqrtStd, kMeanPlusStd, kFixed");
  require(std::isfinite(threshold_n) && threshold_n > 0, "threshold_n",
          fmt::format("finite and > 0, got {:f}", threshold_n));
  require(std::isfinite(fixed_level) && fixed_level >= 0 && fixed_level < 255, "fixed_level",
          fmt::format("in [0, 255), got {:f}", fixed_level));
  require(std::isfinite(min_level) && min_level >= 0 && min_level < 255, "min_level",
          fmt::format("in [0, 255), got {:f}", min_level));
  require(jitter_frames >= 0, "jitter_frames", fmt::format(">= 0, got {}", jitter_frames));
  require(jitter_dilation_px >= 0, "jitter_dilation_px",
          fmt::format(">= 0, got {}", jitter_dilation_px));
  require(min_area_px >= 1, "min_area_px", fmt::format(">= 1, got {}", min_area_px));
}

FmocDetector::FmocDetector(const FmocOptions& options) : options_(options) { options_.Check(); }

double FmocDetector::Level(const cv::Mat& diff) const {
  double level = options_.fixed_level;
  if (options_.threshold != FmocOptions::Threshold::kFixed) {
    cv::Scalar mean, stddev;
    cv::meanStdDev(diff, mean, stddev);
    const double spread = options_.threshold == FmocOptions::Threshold::kMeanPlusSqrtStd
                              ? std::sqrt(stddev[0])
                              : stddev[0];
    level = mean[0] + options_.threshold_n * spread;
  }
  return std::max(level, options_.min_level);
}

cv::Mat FmocDetector::ThresholdedDifference(const cv::Mat& a, const cv::Mat& b) const {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  // THRESH_BINARY sets diff > level; on 8-bit input OpenCV compares against
  // floor(level), which is the same test for integer differences.
  cv::Mat mask;
  cv::threshold(diff, mask, Level(diff), 255, cv::THRESH_BINARY);
  return mask;
}

FmocDetector::OuterKeep FmocDetector::OuterTest(const cv::Mat& before, const cv::Mat& now,
                                                const cv::Mat& after, bool want_relative) const {
  cv::Mat outer;
  cv::absdiff(before, after, outer);
  const double level = Level(outer);
  OuterKeep keep;
  cv::threshold(outer, keep.absolute, level, 255, cv::THRESH_BINARY_INV);  // NOT d(t-k, t+k)
  if (!want_relative) return keep;
  cv::Mat to_before, to_after, margin, stands_out;
  cv::absdiff(now, before, to_before);
  cv::absdiff(now, after, to_after);
  cv::min(to_before, to_after, margin);
  cv::subtract(margin, outer, margin);  // saturates at 0
  cv::threshold(margin, stands_out, level, 255, cv::THRESH_BINARY);
  cv::bitwise_or(keep.absolute, stands_out, keep.relative);
  return keep;
}

namespace {

// Refuses an empty frame, one not CV_8UC1, or (after the first) one of
// another size than `first_size`.
void CheckPushedFrame(const cv::Mat& grey_u8, int frame_index, const cv::Size& first_size) {
  const std::string where = fmt::format("FmocDetector::Push(frame {})", frame_index);
  if (grey_u8.empty()) throw InputError(where, "expected a non-empty frame");
  if (grey_u8.type() != CV_8UC1) {
    throw InputError(where,
                     fmt::format("expected a single-channel 8-bit (CV_8UC1) frame, got type {}",
                                 grey_u8.type()));
  }
  if (frame_index > 0 && grey_u8.size() != first_size) {
    throw InputError(
        where, fmt::format("expected a {}x{} frame like the first, got {}x{}", first_size.width,
                           first_size.height, grey_u8.cols, grey_u8.rows));
  }
}

// F^t: D^t without the pixels of the recent D (dilated by `dilation_px`),
// the camera-shake suppression; D^t itself when there are none.
cv::Mat SuppressRecentMotion(const cv::Mat& d, const std::deque<cv::Mat>& past_d, int dilation_px) {
  if (past_d.empty()) return d;
  cv::Mat recent = past_d.front().clone();
  for (size_t i = 1; i < past_d.size(); ++i) cv::bitwise_or(recent, past_d[i], recent);
  if (dilation_px > 0) {
    const int side = 2 * dilation_px + 1;
    cv::dilate(recent, recent, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(side, side)));
  }
  cv::Mat f;  // a buffer of its own
  cv::subtract(d, recent, f);
  return f;
}

// The mean of (2 I_t - I_{t-k} - I_{t+k}) / 2 over the pixels of component
// `label` in its bounding box.
double ComponentContrast(const cv::Mat& labels, int label, const cv::Rect& box, int area,
                         const cv::Mat& before, const cv::Mat& now, const cv::Mat& after) {
  long sum = 0;  // of 2 I_t - I_{t-k} - I_{t+k}
  for (int y = box.y; y < box.y + box.height; ++y) {
    const int* row_label = labels.ptr<int>(y);
    const uint8_t *b = before.ptr<uint8_t>(y), *m = now.ptr<uint8_t>(y), *a = after.ptr<uint8_t>(y);
    for (int x = box.x; x < box.x + box.width; ++x) {
      if (row_label[x] == label) sum += 2 * m[x] - b[x] - a[x];
    }
  }
  return 0.5 * static_cast<double>(sum) / area;
}

// The 8-connected components of `f` of at least `min_area_px` pixels, as
// candidates of `frame`; `before`, `now`, `after` are frames t - k, t, t + k.
std::vector<MotionCandidate> MotionComponents(const cv::Mat& f, int frame,
                                              const FmocOptions& options, const cv::Mat& before,
                                              const cv::Mat& now, const cv::Mat& after) {
  std::vector<MotionCandidate> candidates;
  cv::Mat labels, stats, centroids;
  const int num = cv::connectedComponentsWithStats(f, labels, stats, centroids, 8, CV_32S);
  for (int label = 1; label < num; ++label) {
    const int area = stats.at<int>(label, cv::CC_STAT_AREA);
    if (area < options.min_area_px) continue;
    MotionCandidate c;
    c.frame = frame;
    c.box =
        cv::Rect(stats.at<int>(label, cv::CC_STAT_LEFT), stats.at<int>(label, cv::CC_STAT_TOP),
                 stats.at<int>(label, cv::CC_STAT_WIDTH), stats.at<int>(label, cv::CC_STAT_HEIGHT));
    if (options.node_position == FmocOptions::NodePosition::kBoxCentre) {
      c.centroid =
          Eigen::Vector2d(c.box.x + 0.5 * (c.box.width - 1), c.box.y + 0.5 * (c.box.height - 1));
    } else {
      c.centroid = Eigen::Vector2d(centroids.at<double>(label, 0), centroids.at<double>(label, 1));
    }
    c.area_px = area;
    c.contrast = ComponentContrast(labels, label, c.box, area, before, now, after);
    candidates.push_back(c);
  }
  return candidates;
}

}  // namespace

std::optional<FmocFrame> FmocDetector::Push(const cv::Mat& grey_u8) {
  CheckPushedFrame(grey_u8, frames_pushed_, size_);
  if (frames_pushed_ == 0) size_ = grey_u8.size();

  const int k = options_.k;
  const int n = frames_pushed_++;
  frames_.push_back(grey_u8.clone());
  if (static_cast<int>(frames_.size()) > 2 * k + 1) frames_.pop_front();
  if (n < k) return std::nullopt;

  // d(n - k, n); frames_ holds frames n - size + 1 .. n.
  const int size = static_cast<int>(frames_.size());
  pair_masks_.push_back(ThresholdedDifference(frames_[size - 1 - k], frames_.back()));
  // Keep d(s, s + k) for s = n - 2k .. n - k: k + 1 masks.
  if (static_cast<int>(pair_masks_.size()) > k + 1) pair_masks_.pop_front();

  FmocFrame out;
  out.frame = n - k;
  if (out.frame < k) return out;

  // Frame t = n - k has t - k = n - 2k (frames_.front()) and t + k = n.
  const cv::Mat& d_before = pair_masks_.front();  // d(t - k, t)
  const cv::Mat& d_after = pair_masks_.back();    // d(t, t + k)
  cv::Mat moved;                                  // d(t - k, t) AND d(t, t + k)
  cv::bitwise_and(d_before, d_after, moved);
  const bool want_relative = options_.relative_outer_test || keep_path_candidates_;
  const OuterKeep keep = OuterTest(frames_.front(), frames_[k], frames_.back(), want_relative);
  cv::Mat d;  // D^t, a buffer of its own: it is kept in past_d_
  cv::bitwise_and(moved, options_.relative_outer_test ? keep.relative : keep.absolute, d);

  const cv::Mat f = SuppressRecentMotion(d, past_d_, options_.jitter_dilation_px);
  if (options_.jitter_frames > 0) {
    past_d_.push_back(d);
    if (static_cast<int>(past_d_.size()) > options_.jitter_frames) past_d_.pop_front();
  }

  // Frame t is frames_[k]: frames_ holds t - k .. t + k.
  out.candidates =
      MotionComponents(f, out.frame, options_, frames_.front(), frames_[k], frames_.back());
  if (keep_path_candidates_) {
    // Never written into d's buffer: d lives on in past_d_.
    cv::Mat path;
    if (options_.relative_outer_test) {
      path = d;
    } else {
      cv::bitwise_and(moved, keep.relative, path);
    }
    out.path_candidates =
        MotionComponents(path, out.frame, options_, frames_.front(), frames_[k], frames_.back());
  }
  last_motion_mask_ = f;
  return out;
}

std::vector<std::vector<MotionCandidate>> DetectMotionCandidates(
    const std::vector<cv::Mat>& grey_frames, const FmocOptions& options,
    std::vector<std::vector<MotionCandidate>>* path_candidates) {
  FmocDetector detector(options);
  detector.keep_path_candidates(path_candidates != nullptr);
  std::vector<std::vector<MotionCandidate>> result(grey_frames.size());
  if (path_candidates) path_candidates->assign(grey_frames.size(), {});
  for (const cv::Mat& frame : grey_frames) {
    if (std::optional<FmocFrame> emitted = detector.Push(frame)) {
      result[emitted->frame] = std::move(emitted->candidates);
      if (path_candidates) {
        (*path_candidates)[emitted->frame] = std::move(emitted->path_candidates);
      }
    }
  }
  return result;
}

}  // namespace lego
