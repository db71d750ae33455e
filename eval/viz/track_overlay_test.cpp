#include "eval/viz/track_overlay.h"

#include <gtest/gtest.h>

namespace lego {
namespace {

BlockTrack Constructed() {
  BlockTrack b;
  b.name = "cam";
  b.fps = 30;
  for (int n = 0; n < 3; ++n) {
    BallObservation o;
    o.frame = n;
    o.pixel = {100.0 + 20 * n, 50.0};
    b.ball.points.push_back(o);
  }
  PlayTrack play;
  BatObservation bat;
  bat.frame = 2;
  bat.ends = BatEnds{{300, 150}, {200, 150}};  // tip, base
  play.bat.points.push_back(bat);
  play.first_movement.frame = 1;
  b.players = play;
  return b;
}

int Brightness(const cv::Mat& img, int x, int y) {
  const cv::Vec3b v = img.at<cv::Vec3b>(y, x);
  return v[0] + v[1] + v[2];
}

TEST(TrackOverlay, DrawsTheBallTrailTheFramesRingAndTheBatOnlyThere) {
  const BlockTrack b = Constructed();
  cv::Mat img(240, 400, CV_8UC3, cv::Scalar::all(0));
  DrawTrackOverlay(b, 2, &img);
  // The trail from (100, 50) to (140, 50) and the ring of radius 6 at (140, 50).
  EXPECT_GT(Brightness(img, 110, 50), 0);
  EXPECT_GT(Brightness(img, 146, 50), 0);
  EXPECT_EQ(Brightness(img, 140, 53), 0);  // the ring is hollow (off the trail)
  // The bat from base (200, 150) to tip (300, 150), green.
  const cv::Vec3b mid = img.at<cv::Vec3b>(150, 250);
  EXPECT_GT(mid[1], 200);
  EXPECT_LT(mid[0] + mid[2], 50);
  // Nothing elsewhere: below the bat, right of everything.
  EXPECT_EQ(Brightness(img, 250, 200), 0);
  EXPECT_EQ(Brightness(img, 390, 230), 0);
}

TEST(TrackOverlay, EventNamesShowForHalfASecondAfterTheirFrame) {
  const BlockTrack b = Constructed();  // first movement at frame 1, 30 fps: frames 1-15
  auto text_pixels = [&](int frame) {
    cv::Mat img(240, 400, CV_8UC3, cv::Scalar::all(0));
    DrawTrackOverlay(b, frame, &img);
    return cv::countNonZero(cv::Mat(img(cv::Rect(0, 0, 160, 24)).clone().reshape(1)));
  };
  EXPECT_EQ(text_pixels(0), 0);
  EXPECT_GT(text_pixels(1), 20);
  EXPECT_GT(text_pixels(15), 20);
  EXPECT_EQ(text_pixels(16), 0);
}

}  // namespace
}  // namespace lego
