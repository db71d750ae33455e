#include "tracker/ball/fmoc.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "tracker/core/input_error.h"
#include "tracker/core/random_streams.h"

namespace lego {
namespace {

constexpr int kWidth = 320;
constexpr int kHeight = 180;

// Mid-grey background plus i.i.d. Gaussian noise (sigma grey levels), as float.
cv::Mat NoisyBackground(pcg32& rng, double sigma, int width = kWidth, int height = kHeight) {
  cv::Mat img(height, width, CV_32F, cv::Scalar(128));
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      img.at<float>(y, x) += static_cast<float>(sigma * StandardNormal(rng));
    }
  }
  return img;
}

// Adds a disc of the given radius and contrast centred at `center` (pixel
// coordinates, origin at the top-left pixel centre), anti-aliased by 8x8
// supersampling of each pixel's area.
void AddDisc(cv::Mat& img, const Eigen::Vector2d& center, double radius, double contrast) {
  const int x0 = static_cast<int>(std::floor(center.x() - radius - 1));
  const int x1 = static_cast<int>(std::ceil(center.x() + radius + 1));
  const int y0 = static_cast<int>(std::floor(center.y() - radius - 1));
  const int y1 = static_cast<int>(std::ceil(center.y() + radius + 1));
  constexpr int kSub = 8;
  for (int y = std::max(0, y0); y <= std::min(img.rows - 1, y1); ++y) {
    for (int x = std::max(0, x0); x <= std::min(img.cols - 1, x1); ++x) {
      int inside = 0;
      for (int sy = 0; sy < kSub; ++sy) {
        for (int sx = 0; sx < kSub; ++sx) {
          const double px = x - 0.5 + (sx + 0.5) / kSub;
          const double py = y - 0.5 + (sy + 0.5) / kSub;
          const double dx = px - center.x(), dy = py - center.y();
          if (dx * dx + dy * dy <= radius * radius) ++inside;
        }
      }
      img.at<float>(y, x) += static_cast<float>(contrast * inside / (kSub * kSub));
    }
  }
}

cv::Mat ToU8(const cv::Mat& f) {
  cv::Mat out;
  f.convertTo(out, CV_8U);  // rounds and saturates
  return out;
}

// A disc of radius 3 moving with constant velocity over fresh noise each frame.
std::vector<cv::Mat> MovingDiscClip(int frames, const Eigen::Vector2d& start,
                                    const Eigen::Vector2d& velocity, unsigned seed,
                                    std::vector<Eigen::Vector2d>* centers) {
  pcg32 rng(seed, 1);
  std::vector<cv::Mat> clip;
  for (int t = 0; t < frames; ++t) {
    cv::Mat img = NoisyBackground(rng, 2.0);
    const Eigen::Vector2d c = start + t * velocity;
    AddDisc(img, c, 3.0, 90.0);
    if (centers) centers->push_back(c);
    clip.push_back(ToU8(img));
  }
  return clip;
}

TEST(FmocOptions, DefaultsAreValidAndBadFieldsAreNamed) {
  EXPECT_NO_THROW(FmocOptions().Check());
  auto expect_field = [](FmocOptions o, const std::string& field) {
    try {
      o.Check();
      ADD_FAILURE() << "no throw for " << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  FmocOptions o;
  o.k = 0;
  expect_field(o, "k");
  o = FmocOptions();
  o.threshold_n = 0;
  expect_field(o, "threshold_n");
  o = FmocOptions();
  o.fixed_level = 255;
  expect_field(o, "fixed_level");
  o = FmocOptions();
  o.min_level = -1;
  expect_field(o, "min_level");
  o = FmocOptions();
  o.jitter_frames = -1;
  expect_field(o, "jitter_frames");
  o = FmocOptions();
  o.min_area_px = 0;
  expect_field(o, "min_area_px");
  EXPECT_THROW(FmocDetector{o}, InputError);
}

TEST(Fmoc, MovingDiscIsFoundInEveryInteriorFrameAtItsCentre) {
  std::vector<Eigen::Vector2d> centers;
  const int n = 24;
  const auto clip = MovingDiscClip(n, {15.3, 40.6}, {12.0, 3.7}, 1, &centers);
  const FmocOptions options;  // k = 1
  const auto result = DetectMotionCandidates(clip, options);
  ASSERT_EQ(result.size(), clip.size());
  EXPECT_TRUE(result.front().empty());
  EXPECT_TRUE(result.back().empty());
  for (int t = 1; t + 1 < n; ++t) {
    // Exactly one candidate: the disc; noise never forms a 20-pixel component.
    ASSERT_EQ(result[t].size(), 1u) << "frame " << t;
    const MotionCandidate& c = result[t][0];
    EXPECT_EQ(c.frame, t);
    EXPECT_LT((c.centroid - centers[t]).norm(), 1.5) << "frame " << t;
    EXPECT_GE(c.area_px, options.min_area_px);
    EXPECT_TRUE(c.box.contains(cv::Point(static_cast<int>(std::lround(centers[t].x())),
                                         static_cast<int>(std::lround(centers[t].y())))));
  }
}

// An L of 19 pixels that is only in frame 1: column x = 10, rows 10-19, and
// row y = 19, columns 11-19. Its box spans 10-19 on both axes (centre 14.5,
// 14.5); its centroid is ((10 * 10 + 11 + ... + 19) / 19, (10 + ... + 19 +
// 9 * 19) / 19) = (235 / 19, 316 / 19).
TEST(Fmoc, NodePositionIsTheCentroidOrTheBoxCentre) {
  std::vector<cv::Mat> clip(3, cv::Mat(40, 40, CV_8UC1, cv::Scalar(20)));
  clip[1] = clip[0].clone();
  for (int y = 10; y <= 19; ++y) clip[1].at<uint8_t>(y, 10) = 220;
  for (int x = 11; x <= 19; ++x) clip[1].at<uint8_t>(19, x) = 220;
  FmocOptions o;
  o.min_area_px = 19;
  o.jitter_frames = 0;
  o.node_position = FmocOptions::NodePosition::kCentroid;
  auto result = DetectMotionCandidates(clip, o);
  ASSERT_EQ(result[1].size(), 1u);
  EXPECT_NEAR(result[1][0].centroid.x(), 235.0 / 19, 1e-9);
  EXPECT_NEAR(result[1][0].centroid.y(), 316.0 / 19, 1e-9);
  o.node_position = FmocOptions::NodePosition::kBoxCentre;
  result = DetectMotionCandidates(clip, o);
  ASSERT_EQ(result[1].size(), 1u);
  EXPECT_DOUBLE_EQ(result[1][0].centroid.x(), 14.5);
  EXPECT_DOUBLE_EQ(result[1][0].centroid.y(), 14.5);
  EXPECT_EQ(result[1][0].area_px, 19);
}

TEST(Fmoc, StaticDiscIsNeverACandidate) {
  pcg32 rng(2, 1);
  std::vector<cv::Mat> clip;
  for (int t = 0; t < 20; ++t) {
    cv::Mat img = NoisyBackground(rng, 2.0);
    AddDisc(img, {160.2, 90.7}, 3.0, 90.0);
    clip.push_back(ToU8(img));
  }
  for (int jitter : {0, 3}) {
    FmocOptions options;
    options.jitter_frames = jitter;
    const auto result = DetectMotionCandidates(clip, options);
    for (size_t t = 0; t < result.size(); ++t) {
      EXPECT_TRUE(result[t].empty()) << "frame " << t << " jitter " << jitter;
    }
  }
}

TEST(Fmoc, NoiselessStaticVideoHasNoCandidatesThanksToTheLevelFloor) {
  // A perfectly static frame with one-level flicker in a block: std is tiny,
  // so without the floor the level would sit near 0 and flag the flicker.
  std::vector<cv::Mat> clip;
  for (int t = 0; t < 8; ++t) {
    cv::Mat img(kHeight, kWidth, CV_8U, cv::Scalar(100));
    img(cv::Rect(50, 50, 10, 10)).setTo(t % 2 == 0 ? 100 : 101);
    clip.push_back(img);
  }
  FmocOptions options;
  options.jitter_frames = 0;
  for (const auto& frame : DetectMotionCandidates(clip, options)) EXPECT_TRUE(frame.empty());
  options.min_level = 0;  // without the floor, the flicker is motion
  int with_zero_floor = 0;
  for (const auto& frame : DetectMotionCandidates(clip, options)) {
    with_zero_floor += static_cast<int>(frame.size());
  }
  EXPECT_GT(with_zero_floor, 0);
}

// A textured scene seen by a camera shaking randomly by whole pixels: every
// frame is shifted by an independent (dx, dy) in {-1, 0, 1}^2, plus sensor
// noise. Optionally a disc (radius 3) moves across it at 12 px/frame.
std::vector<cv::Mat> ShakingClip(unsigned seed, int frames, std::vector<Eigen::Vector2d>* disc) {
  pcg32 rng(seed, 2);
  const int margin = 4;
  cv::Mat texture(kHeight + 2 * margin, kWidth + 2 * margin, CV_32F);
  for (int y = 0; y < texture.rows; ++y) {
    for (int x = 0; x < texture.cols; ++x) {
      texture.at<float>(y, x) = static_cast<float>(StandardNormal(rng));
    }
  }
  cv::GaussianBlur(texture, texture, cv::Size(0, 0), 1.5);
  cv::normalize(texture, texture, 40, 220, cv::NORM_MINMAX);
  std::vector<cv::Mat> clip;
  for (int t = 0; t < frames; ++t) {
    const int dx = UniformInt(rng, -1, 1), dy = UniformInt(rng, -1, 1);
    cv::Mat img = texture(cv::Rect(margin + dx, margin + dy, kWidth, kHeight)).clone();
    for (int y = 0; y < img.rows; ++y) {
      for (int x = 0; x < img.cols; ++x) {
        img.at<float>(y, x) += static_cast<float>(2.0 * StandardNormal(rng));
      }
    }
    if (disc) {
      disc->push_back(Eigen::Vector2d(12.3 + 12 * t, 100.6 - 2 * t));
      AddDisc(img, disc->back(), 3.0, 120.0);
    }
    clip.push_back(ToU8(img));
  }
  return clip;
}

int CountCandidates(const std::vector<cv::Mat>& clip, int jitter_frames, int dilation_px) {
  FmocOptions options;
  options.jitter_frames = jitter_frames;
  options.jitter_dilation_px = dilation_px;
  int total = 0;
  for (const auto& frame : DetectMotionCandidates(clip, options)) {
    total += static_cast<int>(frame.size());
  }
  return total;
}

// The share of shake candidates that survive suppression varies a lot from
// clip to clip (pcg32 clips of seeds 3-12: 0.09-0.59), so the counts are
// pooled over ten clips whose seeds (3..12) were fixed before measuring.
// Measured (pcg32 stream 2, 40 frames each): jitter off 2238 candidates,
// m = 3 448 (pooled share 0.20), m = 3 dilated by 1 px 172 (0.38 of m = 3).
// The bounds: the shake produces motion (100 candidates a clip, as the
// former 300 over three clips), suppression removes at least half of it
// (0.20 against 0.5: about five standard errors of the pooled share, whose
// per-clip spread is about 0.18), and dilating the removed set by the shake
// amplitude removes at least half of what is left (unchanged bound).
TEST(Fmoc, JitterSuppressionRemovesCameraShake) {
  constexpr unsigned kFirstSeed = 3, kClips = 10;
  int off = 0, on = 0, dilated = 0;
  for (unsigned seed = kFirstSeed; seed < kFirstSeed + kClips; ++seed) {
    const auto clip = ShakingClip(seed, 40, nullptr);
    off += CountCandidates(clip, 0, 0);
    on += CountCandidates(clip, 3, 0);
    dilated += CountCandidates(clip, 3, 1);
  }
  std::cout << "camera shake candidates over " << kClips << " x 40 frames: jitter off " << off
            << ", m = 3 " << on << " (share " << static_cast<double>(on) / off
            << "), m = 3 dilated by 1 px " << dilated << "\n";
  EXPECT_GT(off, 100 * static_cast<int>(kClips));  // the shake really produces motion candidates
  EXPECT_LT(on * 2, off);
  // Growing the removed set by the shake amplitude removes more of it.
  EXPECT_LT(dilated * 2, on);
}

TEST(Fmoc, BallIsMostlyFoundUnderCameraShakeWithJitterSuppression) {
  // Shake differences also fall on the ball (through NOT d(t-k, t+k) and the
  // removed union), eroding it toward min_area_px, so a few frames are lost;
  // with the paper's defaults the ball must survive in at least 80% of them
  // (measured on the pcg32 clip of seed 7: 21 of 23 frames; 15 with a 1 px
  // dilation, which is not asserted).
  std::vector<Eigen::Vector2d> disc;
  const int n = 25;
  const auto clip = ShakingClip(7, n, &disc);
  for (int dilation : {0, 1}) {
    FmocOptions options;
    options.jitter_dilation_px = dilation;
    const auto result = DetectMotionCandidates(clip, options);
    int found = 0;
    for (int t = 1; t + 1 < n; ++t) {
      for (const MotionCandidate& c : result[t]) {
        if ((c.centroid - disc[t]).norm() < 1.5) {
          ++found;
          break;
        }
      }
    }
    std::cout << "ball under shake, jitter_dilation_px " << dilation << ": found in " << found
              << " of " << n - 2 << " frames\n";
    if (dilation == 0) {
      EXPECT_GE(found * 5, (n - 2) * 4);
    }
  }
}

TEST(Fmoc, LargerKFindsSlowerMotion) {
  // A disc moving 4 px/frame overlaps itself from frame to frame (diameter 6),
  // so with k = 1 D^t keeps only slivers of it; with k = 2 it moves 8 px
  // between the compared frames and D^t is the whole disc. Jitter suppression
  // is off: it removes, by design, anything that moves less than its size.
  std::vector<Eigen::Vector2d> centers;
  const int n = 30;
  const auto clip = MovingDiscClip(n, {30.4, 60.2}, {4.0, 1.0}, 4, &centers);
  FmocOptions k1;
  k1.jitter_frames = 0;
  FmocOptions k2 = k1;
  k2.k = 2;
  const auto r1 = DetectMotionCandidates(clip, k1);
  const auto r2 = DetectMotionCandidates(clip, k2);
  for (int t = 0; t < n; ++t) EXPECT_TRUE(r1[t].empty()) << "k=1 frame " << t;
  for (int t = 0; t < n; ++t) {
    if (t < 2 || t + 2 >= n) {
      EXPECT_TRUE(r2[t].empty());
      continue;
    }
    ASSERT_EQ(r2[t].size(), 1u) << "k=2 frame " << t;
    EXPECT_LT((r2[t][0].centroid - centers[t]).norm(), 1.5) << "k=2 frame " << t;
  }
}

TEST(Fmoc, StreamingEmitsEachFrameOnceInOrderAndMatchesBatch) {
  std::vector<Eigen::Vector2d> centers;
  const auto clip = MovingDiscClip(12, {20, 30}, {15, 5}, 5, &centers);
  FmocOptions options;
  options.k = 2;
  const auto batch = DetectMotionCandidates(clip, options);
  FmocDetector detector(options);
  cv::Mat buffer;  // reused, as a video reader would
  for (size_t n = 0; n < clip.size(); ++n) {
    clip[n].copyTo(buffer);
    const auto out = detector.Push(buffer);
    buffer.setTo(0);
    if (n < 2) {
      EXPECT_FALSE(out.has_value());
      continue;
    }
    ASSERT_TRUE(out.has_value());
    EXPECT_EQ(out->frame, static_cast<int>(n) - 2);
    ASSERT_EQ(out->candidates.size(), batch[out->frame].size());
    for (size_t i = 0; i < out->candidates.size(); ++i) {
      EXPECT_EQ(out->candidates[i].centroid, batch[out->frame][i].centroid);
    }
  }
  EXPECT_EQ(detector.frames_pushed(), 12);
}

TEST(Fmoc, RejectsBadFrames) {
  FmocDetector detector{FmocOptions()};
  EXPECT_THROW(detector.Push(cv::Mat()), InputError);
  EXPECT_THROW(detector.Push(cv::Mat(10, 10, CV_8UC3, cv::Scalar::all(0))), InputError);
  detector.Push(cv::Mat(10, 10, CV_8U, cv::Scalar(0)));
  EXPECT_THROW(detector.Push(cv::Mat(10, 12, CV_8U, cv::Scalar(0))), InputError);
}

// Full-size frames: one candidate per frame where t-1 and t+1 exist (the
// speed of this path is measured by the fmoc benchmark, not here).
TEST(Fmoc, FindsTheDiscInEveryFrameAt960x540) {
  pcg32 rng(6, 1);
  std::vector<cv::Mat> clip;
  for (int t = 0; t < 30; ++t) {
    cv::Mat img = NoisyBackground(rng, 2.0, 960, 540);
    AddDisc(img, {100.0 + 20 * t, 200.0}, 3.0, 90.0);
    clip.push_back(ToU8(img));
  }
  FmocDetector detector{FmocOptions()};
  int found = 0;
  for (const cv::Mat& frame : clip) {
    if (const auto out = detector.Push(frame)) found += static_cast<int>(out->candidates.size());
  }
  EXPECT_EQ(found, 28);
}

TEST(Fmoc, ContrastTellsABrightBallFromADarkShadow) {
  // A disc 90 grey levels above the background and one 90 below (a shadow),
  // far apart, moving 8 px per frame. Each candidate's contrast is the disc's
  // mean coverage of its pixels times +-90: at least half of it, since a
  // pixel enters the component only when its coverage clears the threshold
  // and the r = 3 disc has more interior than rim pixels.
  pcg32 rng(11, 1);
  std::vector<cv::Mat> clip;
  for (int t = 0; t < 9; ++t) {
    cv::Mat img = NoisyBackground(rng, 2.0);
    AddDisc(img, {20.0 + 8 * t, 30.0}, 3.0, 90.0);
    AddDisc(img, {20.0 + 8 * t, 90.0}, 3.0, -90.0);
    clip.push_back(ToU8(img));
  }
  const auto per_frame = DetectMotionCandidates(clip, FmocOptions());
  int bright = 0, dark = 0;
  for (size_t t = 1; t + 1 < per_frame.size(); ++t) {
    for (const MotionCandidate& c : per_frame[t]) {
      if (c.centroid.y() < 60) {
        EXPECT_GT(c.contrast, 45.0) << "frame " << t;
        EXPECT_LE(c.contrast, 90.0 + 8.0) << "frame " << t;  // + noise
        ++bright;
      } else {
        EXPECT_LT(c.contrast, -45.0) << "frame " << t;
        EXPECT_GE(c.contrast, -90.0 - 8.0) << "frame " << t;
        ++dark;
      }
    }
  }
  EXPECT_EQ(bright, 7);
  EXPECT_EQ(dark, 7);
}

// A ball (radius 3, +100 grey levels) moving 8 px per frame along a band that
// brightens by 15 grey levels every frame (what the pitcher's body does behind
// the ball right after the release, as seen from the plate). At the ball,
// I_{t-1} and I_{t+1} differ by 30 levels, above the outer difference's level
// (about 23: the band makes a third of that image 30), so the paper's
// NOT d(t-1, t+1) erases it; the ball's core stands out from both neighbours
// by 100 - 15, more than 30 plus that level, so the relative test keeps it.
// The band changes monotonically (d0 = 2 d+-) and is never a candidate.
std::vector<cv::Mat> BallOverBrighteningBand(std::vector<Eigen::Vector2d>* centers) {
  pcg32 rng(21, 1);
  std::vector<cv::Mat> clip;
  for (int t = 0; t < 10; ++t) {
    cv::Mat img = NoisyBackground(rng, 2.0);
    img(cv::Rect(0, 60, kWidth, 60)) -= cv::Scalar(108.0 - 15.0 * t);  // 20 + 15 t
    const Eigen::Vector2d c(30.0 + 8 * t, 90.0);
    AddDisc(img, c, 3.0, 100.0);
    centers->push_back(c);
    clip.push_back(ToU8(img));
  }
  return clip;
}

TEST(Fmoc, RelativeOuterTestKeepsABallOverAChangingBackground) {
  std::vector<Eigen::Vector2d> centers;
  const auto clip = BallOverBrighteningBand(&centers);
  auto found_in = [&](const std::vector<std::vector<MotionCandidate>>& per_frame) {
    int found = 0;
    for (size_t t = 1; t + 1 < per_frame.size(); ++t) {
      for (const MotionCandidate& c : per_frame[t]) {
        if ((c.centroid - centers[t]).norm() < 1.5) {
          ++found;
        } else {
          ADD_FAILURE() << "frame " << t << ": a candidate off the ball at " << c.centroid.x()
                        << ", " << c.centroid.y();
        }
      }
    }
    return found;
  };
  FmocOptions paper;
  paper.min_area_px = 8;  // the relative test keeps the disc's core, not its rim
  EXPECT_EQ(found_in(DetectMotionCandidates(clip, paper)), 0);
  FmocOptions relative = paper;
  relative.relative_outer_test = true;
  EXPECT_EQ(found_in(DetectMotionCandidates(clip, relative)), 8);  // every interior frame
  // The path candidates use the relative test whatever the option says.
  std::vector<std::vector<MotionCandidate>> path;
  DetectMotionCandidates(clip, paper, &path);
  EXPECT_EQ(found_in(path), 8);
}

// Asking for the path candidates never changes the candidates: the D images
// kept for jitter suppression are the paper's, not the path's. A still 10x10
// patch reads 100, 200, 140, 200, 200, ... grey levels in frames 0, 1, 2, ...:
// in frame 1 only the relative test keeps it (I_0 and I_2 differ by 40, I_1
// stands out from both by 60), in frame 2 the paper's D holds it (I_1 = I_3).
// Were frame 1's relative D kept for suppression, frame 2 would lose it.
TEST(Fmoc, PathCandidatesLeaveTheCandidatesAlone) {
  pcg32 rng(29, 1);
  const double levels[] = {100, 200, 140, 200, 200, 200, 200};
  std::vector<cv::Mat> clip;
  for (double level : levels) {
    cv::Mat img = NoisyBackground(rng, 1.0);
    img(cv::Rect(100, 80, 10, 10)).setTo(cv::Scalar(level));
    clip.push_back(ToU8(img));
  }
  FmocOptions options;
  options.jitter_frames = 3;
  std::vector<std::vector<MotionCandidate>> path;
  const auto with_path = DetectMotionCandidates(clip, options, &path);
  const auto without = DetectMotionCandidates(clip, options);
  auto patch_in = [](const std::vector<MotionCandidate>& frame) {
    for (const MotionCandidate& c : frame) {
      if ((c.centroid - Eigen::Vector2d(104.5, 84.5)).norm() < 1) return true;
    }
    return false;
  };
  EXPECT_TRUE(patch_in(path[1]));      // the relative test keeps it in frame 1
  EXPECT_FALSE(patch_in(without[1]));  // the paper's does not
  EXPECT_TRUE(patch_in(without[2]));   // and keeps it in frame 2
  EXPECT_TRUE(patch_in(with_path[2])) << "frame 1's path D suppressed frame 2's candidate";
  ASSERT_EQ(with_path.size(), without.size());
  for (size_t t = 0; t < without.size(); ++t) {
    ASSERT_EQ(with_path[t].size(), without[t].size()) << "frame " << t;
    for (size_t i = 0; i < without[t].size(); ++i) {
      EXPECT_EQ(with_path[t][i].centroid, without[t][i].centroid) << "frame " << t;
    }
  }
}

// A disc (the arm) moving 8 px per frame with the ball two frames behind it on
// the same line: the ball is always where the arm was two frames before, so
// jitter suppression over m = 3 frames erases it, while the path candidates,
// taken before suppression, keep it.
TEST(Fmoc, PathCandidatesAreTakenBeforeJitterSuppression) {
  pcg32 rng(23, 1);
  std::vector<cv::Mat> clip;
  for (int t = 0; t < 12; ++t) {
    cv::Mat img = NoisyBackground(rng, 2.0);
    AddDisc(img, {46.0 + 8 * t, 50.0}, 3.0, 60.0);  // the arm
    AddDisc(img, {30.0 + 8 * t, 50.0}, 3.0, 60.0);  // the ball, 16 px behind
    clip.push_back(ToU8(img));
  }
  FmocOptions options;
  options.jitter_frames = 3;
  std::vector<std::vector<MotionCandidate>> path;
  const auto suppressed = DetectMotionCandidates(clip, options, &path);
  int ball_suppressed = 0, ball_path = 0, arm_suppressed = 0;
  for (int t = 4; t + 1 < 12; ++t) {  // once three earlier D images exist
    const Eigen::Vector2d ball(30.0 + 8 * t, 50.0), arm(46.0 + 8 * t, 50.0);
    for (const MotionCandidate& c : suppressed[t]) {
      ball_suppressed += (c.centroid - ball).norm() < 1.5 ? 1 : 0;
      arm_suppressed += (c.centroid - arm).norm() < 1.5 ? 1 : 0;
    }
    for (const MotionCandidate& c : path[t]) ball_path += (c.centroid - ball).norm() < 1.5 ? 1 : 0;
  }
  EXPECT_EQ(arm_suppressed, 7);  // frames 4..10: the arm, ahead, passes
  EXPECT_EQ(ball_suppressed, 0);
  EXPECT_EQ(ball_path, 7);
}

}  // namespace
}  // namespace lego
