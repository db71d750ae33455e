#include "sim/video_writer.h"

#include "tracker/core/test_util.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "tracker/core/input_error.h"
#include "tracker/core/video_reader.h"

namespace lego {
namespace {

using ::lego::testing::InputErrorText;
using ::lego::testing::TempDir;

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr int kWidth = 64;
constexpr int kHeight = 48;
constexpr int kFrames = 12;
constexpr int kSquare = 8;       // side of the bright square, px
constexpr int kSquareX0 = 4;     // left column of the square in frame 0
constexpr int kSquareY0 = 20;    // top row of the square
constexpr uint8_t kBackground = 40;
constexpr uint8_t kBright = 220;

// Frame i: grey background, a bright kSquare x kSquare square whose left
// column is kSquareX0 + 4 i.
cv::Mat PatternFrame(int i) {
  cv::Mat bgr(kHeight, kWidth, CV_8UC3, cv::Scalar(kBackground, kBackground, kBackground));
  bgr(cv::Rect(kSquareX0 + 4 * i, kSquareY0, kSquare, kSquare))
      .setTo(cv::Scalar(kBright, kBright, kBright));
  return bgr;
}

// Centroid of the pixels brighter than halfway between background and square.
cv::Point2d BrightCentroid(const cv::Mat& grey) {
  const double level = 0.5 * (kBackground + kBright);
  double sx = 0, sy = 0, n = 0;
  for (int y = 0; y < grey.rows; ++y) {
    for (int x = 0; x < grey.cols; ++x) {
      if (grey.at<uint8_t>(y, x) > level) {
        sx += x;
        sy += y;
        n += 1;
      }
    }
  }
  return n > 0 ? cv::Point2d(sx / n, sy / n) : cv::Point2d(-1, -1);
}

TEST(VideoWriter, LosslessRoundTripKeepsFramesAndPattern) {
  const TempDir dir;
  const std::string path = dir.File("clip.mp4");
  VideoEncodingOptions options;
  options.crf = 0;
  {
    VideoFileWriter writer(path, 30.0, cv::Size(kWidth, kHeight), options);
    for (int i = 0; i < kFrames; ++i) writer.Write(PatternFrame(i));
    writer.Close();
  }
  ASSERT_TRUE(fs::is_regular_file(path));
  VideoInfo info;
  const std::vector<cv::Mat> frames = ReadVideoGrey(path, &info);
  ASSERT_EQ(static_cast<int>(frames.size()), kFrames);
  EXPECT_EQ(info.frame_count, kFrames);
  EXPECT_EQ(info.width, kWidth);
  EXPECT_EQ(info.height, kHeight);
  EXPECT_NEAR(info.fps, 30.0, 1e-6);
  // Pixel centres are integers, so an 8 px square starting at column c has its
  // centroid at c + 3.5.
  for (int i = 0; i < kFrames; ++i) {
    ASSERT_EQ(frames[i].type(), CV_8UC1);
    const cv::Point2d c = BrightCentroid(frames[i]);
    EXPECT_NEAR(c.x, kSquareX0 + 4 * i + 0.5 * (kSquare - 1), 0.5) << "frame " << i;
    EXPECT_NEAR(c.y, kSquareY0 + 0.5 * (kSquare - 1), 0.5) << "frame " << i;
    // Lossless: the background keeps its grey level away from the square.
    EXPECT_NEAR(frames[i].at<uint8_t>(2, 2), kBackground, 2) << "frame " << i;
    EXPECT_NEAR(frames[i].at<uint8_t>(kSquareY0 + 4, kSquareX0 + 4 * i + 4), kBright, 2)
        << "frame " << i;
  }
}

TEST(VideoWriter, DestroyedWithoutCloseLeavesNoFile) {
  const TempDir dir;
  const std::string path = dir.File("partial.mp4");
  {
    VideoFileWriter writer(path, 60.0, cv::Size(kWidth, kHeight), VideoEncodingOptions{});
    for (int i = 0; i < 3; ++i) writer.Write(PatternFrame(i));
  }
  EXPECT_FALSE(fs::exists(path));
  // Also when an exception unwinds past it.
  try {
    VideoFileWriter writer(path, 60.0, cv::Size(kWidth, kHeight), VideoEncodingOptions{});
    writer.Write(PatternFrame(0));
    throw std::runtime_error("render failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_FALSE(fs::exists(path));
}

TEST(VideoWriter, RejectsBadOptionsAndFrames) {
  const TempDir dir;
  VideoEncodingOptions bad;
  bad.crf = 52;
  EXPECT_THROW(VideoFileWriter(dir.File("a.mp4"), 30.0, cv::Size(kWidth, kHeight), bad),
               InputError);
  VideoFileWriter writer(dir.File("b.mp4"), 30.0, cv::Size(kWidth, kHeight), {});
  EXPECT_THROW(writer.Write(cv::Mat(kHeight, kWidth + 2, CV_8UC3, cv::Scalar::all(0))),
               std::logic_error);
  EXPECT_THROW(writer.Write(cv::Mat(kHeight, kWidth, CV_8UC1, cv::Scalar::all(0))),
               std::logic_error);
}

TEST(VideoWriter, ReadVideoGreyOnMissingFileNamesTheFile) {
  const TempDir dir;
  const std::string path = dir.File("missing.mp4");
  const std::string msg = InputErrorText([&] { ReadVideoGrey(path, nullptr); });
  EXPECT_THAT(msg, HasSubstr(path));
  EXPECT_THAT(msg, HasSubstr("expected a video"));
}

TEST(VideoWriter, ReadVideoGreyOnTextFileNamedMp4NamesTheFile) {
  const TempDir dir;
  const std::string path = dir.File("not_a_video.mp4");
  {
    std::ofstream out(path);
    out << "this is not a video, just some text\n";
  }
  const std::string msg = InputErrorText([&] { ReadVideoGrey(path, nullptr); });
  EXPECT_THAT(msg, HasSubstr(path));
}

}  // namespace
}  // namespace lego
