#include "eval/viz/track_overlay.h"

#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <optional>
#include <vector>

#include "sim/render/video_writer.h"
#include "tracker/core/input_error.h"

namespace lego {
namespace {

// Limbs between the 12 body joints, as slots of kBodyJoints: arms, legs,
// shoulder and hip girdles, the two flanks.
constexpr int kBodyLimbs[][2] = {{0, 1},  {1, 2},   {3, 4}, {4, 5}, {6, 7}, {7, 8},
                                 {9, 10}, {10, 11}, {0, 3}, {6, 9}, {0, 6}, {3, 9}};

const cv::Scalar kBallColor(255, 255, 255);
const cv::Scalar kPitcherColor(255, 200, 0);
const cv::Scalar kBatterColor(0, 0, 255);
const cv::Scalar kBatColor(0, 255, 0);
const cv::Scalar kGloveColor(0, 128, 255);

cv::Point2f P(const Eigen::Vector2d& p) { return {float(p.x()), float(p.y())}; }

void DrawPlayer(const PlayerTrack& player, int frame, const cv::Scalar& color, cv::Mat* bgr) {
  if (frame >= 0 && frame < static_cast<int>(player.localized.frames.size())) {
    const LocalizedFrame& lf = player.localized.frames[frame];
    if (lf.Found()) {
      cv::rectangle(*bgr, cv::Point2f(float(lf.box.left), float(lf.box.top)),
                    cv::Point2f(float(lf.box.right), float(lf.box.bottom)), color, 1);
    }
  }
  const JointTrajectory& t = player.joints;
  const int i = frame - t.first_frame;
  if (i < 0 || i >= t.NumFrames()) return;
  for (const auto& limb : kBodyLimbs) {
    if (t.valid[i][limb[0]] && t.valid[i][limb[1]]) {
      cv::line(*bgr, P(t.px[i][limb[0]]), P(t.px[i][limb[1]]), color, 1, cv::LINE_AA);
    }
  }
  for (int j = 0; j < 12; ++j) {
    if (t.valid[i][j]) cv::circle(*bgr, P(t.px[i][j]), 2, color, cv::FILLED, cv::LINE_AA);
  }
}

struct NamedEvent {
  const char* name;
  std::optional<int> frame;
};

}  // namespace

void DrawTrackOverlay(const BlockTrack& block, int frame, cv::Mat* bgr) {
  // Ball: the trail of detections up to this frame, and this frame's ring.
  const BallObservation* last = nullptr;
  for (const BallObservation& p : block.ball.points) {
    if (p.frame > frame) break;
    if (last) cv::line(*bgr, P(last->pixel), P(p.pixel), kBallColor, 1, cv::LINE_AA);
    last = &p;
  }
  if (last && last->frame == frame) cv::circle(*bgr, P(last->pixel), 6, kBallColor, 1, cv::LINE_AA);

  std::vector<NamedEvent> events;
  if (block.release_frame) events.push_back({"release (ball)", block.release_frame});
  if (block.players) {
    const PlayTrack& play = *block.players;
    if (play.pitcher) DrawPlayer(*play.pitcher, frame, kPitcherColor, bgr);
    if (play.batter) DrawPlayer(*play.batter, frame, kBatterColor, bgr);
    for (const BatObservation& b : play.bat.points) {
      if (b.frame != frame) continue;
      if (b.ends) {
        cv::line(*bgr, P(b.ends->base_px), P(b.ends->tip_px), kBatColor, 2, cv::LINE_AA);
        cv::circle(*bgr, P(b.ends->tip_px), 3, kBatColor, cv::FILLED, cv::LINE_AA);
      } else {
        cv::rectangle(*bgr, cv::Point2f(float(b.box.left), float(b.box.top)),
                      cv::Point2f(float(b.box.right), float(b.box.bottom)), kBatColor, 1);
      }
    }
    for (const GloveObservation& g : play.glove) {
      if (g.frame == frame) cv::circle(*bgr, P(g.centre_px), 5, kGloveColor, 1, cv::LINE_AA);
    }
    events.push_back({"first movement", play.first_movement.frame});
    events.push_back({"release (arm)", play.release_from_arm.release_frame});
    if (play.batter_events.leg_lift) {
      events.push_back({"batter leg lift", play.batter_events.leg_lift->leg_lift_frame});
      events.push_back({"batter foot down", play.batter_events.leg_lift->foot_down_frame});
    }
    if (play.batter_events.first_step) {
      events.push_back({"batter first step", play.batter_events.first_step->frame});
    }
  }
  // Event names for half a second after their frame, stacked at the top left.
  const int hold =
      std::max(1, static_cast<int>(std::lround(0.5 * (block.fps > 0 ? block.fps : 30))));
  int row = 0;
  for (const NamedEvent& e : events) {
    if (!e.frame || frame < *e.frame || frame >= *e.frame + hold) continue;
    cv::putText(*bgr, e.name, cv::Point(8, 18 + 16 * row++), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
}

void WriteTrackOverlayVideo(const BlockTrack& block, const std::string& path) {
  cv::VideoCapture in(block.video);
  if (!in.isOpened()) throw InputError(block.video, "expected a readable video for the overlay");
  const double fps = block.fps > 0 ? block.fps : in.get(cv::CAP_PROP_FPS);
  const std::filesystem::path final_path(path);
  const std::filesystem::path tmp =
      final_path.parent_path() / (".staging_" + final_path.filename().string());
  if (!final_path.parent_path().empty())
    std::filesystem::create_directories(final_path.parent_path());
  {
    std::optional<VideoFileWriter> writer;
    cv::Mat frame;
    for (int n = 0; in.read(frame); ++n) {
      if (!writer) writer.emplace(tmp.string(), fps, frame.size(), VideoEncodingOptions{});
      DrawTrackOverlay(block, n, &frame);
      writer->Write(frame);
    }
    if (!writer) throw InputError(block.video, "expected at least one frame for the overlay");
    writer->Close();
  }
  std::filesystem::rename(tmp, final_path);
}

}  // namespace lego
