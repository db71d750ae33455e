#include "eval/viz/truth_overlay.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "tracker/core/roles.h"

namespace lego {
namespace {

// COCO-18 limbs as OpenPose draws them.
constexpr int kLimbs[][2] = {{1, 2}, {1, 5},  {2, 3},   {3, 4},  {5, 6},   {6, 7},
                             {1, 8}, {8, 9},  {9, 10},  {1, 11}, {11, 12}, {12, 13},
                             {1, 0}, {0, 14}, {14, 16}, {0, 15}, {15, 17}, {8, 11}};

cv::Point2f P(const Eigen::Vector2d& p) { return {float(p.x()), float(p.y())}; }
bool Finite(const Eigen::Vector2d& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

cv::Scalar RoleColor(const std::string& role_name) {
  const std::optional<Role> role = RoleFromName(role_name);
  if (role == Role::kPitcher) return {255, 200, 0};
  if (role == Role::kBatter) return {0, 0, 255};
  if (role == Role::kCatcher) return {0, 200, 255};
  return {200, 0, 200};
}

}  // namespace

void DrawTruthOverlay(const BlockTruth& block, int frame, cv::Mat* bgr) {
  if (frame < 0 || frame >= static_cast<int>(block.frames.size())) return;
  const FrameTruth& f = block.frames[frame];
  for (const PersonFrameTruth& p : f.people) {
    const cv::Scalar color = RoleColor(p.role);
    for (const auto& limb : kLimbs) {
      const Eigen::Vector2d& a = p.joints_px[limb[0]];
      const Eigen::Vector2d& b = p.joints_px[limb[1]];
      if (Finite(a) && Finite(b)) cv::line(*bgr, P(a), P(b), color, 1, cv::LINE_AA);
    }
    for (int j = 0; j < kNumCocoJoints; ++j) {
      if (!Finite(p.joints_px[j])) continue;
      cv::circle(*bgr, P(p.joints_px[j]), 2, color, p.occluded[j] ? 1 : cv::FILLED, cv::LINE_AA);
    }
    cv::rectangle(*bgr, cv::Point2f(float(p.box_px[0]), float(p.box_px[1])),
                  cv::Point2f(float(p.box_px[2]), float(p.box_px[3])), color, 1);
  }
  if (f.bat && Finite(f.bat->knob_px) && Finite(f.bat->tip_px)) {
    cv::line(*bgr, P(f.bat->knob_px), P(f.bat->tip_px), {0, 255, 0}, 2, cv::LINE_AA);
    cv::circle(*bgr, P(f.bat->tip_px), 3, {0, 255, 0}, cv::FILLED, cv::LINE_AA);
  }
  if (f.glove && Finite(f.glove->pixel)) {
    cv::circle(*bgr, P(f.glove->pixel), 4, {0, 128, 255}, 1, cv::LINE_AA);
  }
  if (f.ball.in_image && Finite(f.ball.streak_start_px) && Finite(f.ball.streak_end_px)) {
    cv::line(*bgr, P(f.ball.streak_start_px), P(f.ball.streak_end_px), {255, 255, 255}, 1);
    cv::circle(*bgr, P(f.ball.pixel), 5, {255, 255, 255}, 1, cv::LINE_AA);
  }
}

}  // namespace lego
