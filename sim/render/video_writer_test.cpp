#include "sim/render/video_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <opencv2/imgproc.hpp>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/test_util.h"
#include "tracker/core/decoded_video_cache.h"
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
constexpr int kSquare = 8;     // side of the bright square, px
constexpr int kSquareX0 = 4;   // left column of the square in frame 0
constexpr int kSquareY0 = 20;  // top row of the square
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

// Frame i: the moving square over a seeded noise texture (levels 30..90), so
// every pixel carries information a lossy codec would have to round.
cv::Mat TexturedFrame(int i, uint32_t seed) {
  cv::Mat bgr = PatternFrame(i);
  cv::RNG rng(seed + 7919u * static_cast<uint32_t>(i));
  cv::Mat noise(kHeight, kWidth, CV_8UC3);
  rng.fill(noise, cv::RNG::UNIFORM, cv::Scalar::all(0), cv::Scalar::all(61));
  cv::Mat background(kHeight, kWidth, CV_8UC3, cv::Scalar::all(30));
  background += noise;
  cv::Mat mask;
  cv::inRange(bgr, cv::Scalar::all(kBright), cv::Scalar::all(kBright), mask);
  background.setTo(cv::Scalar::all(kBright), mask);
  return background;
}

void WriteClip(const std::string& path, const VideoEncodingOptions& options, uint32_t seed) {
  VideoFileWriter writer(path, 30.0, cv::Size(kWidth, kHeight), options);
  for (int i = 0; i < kFrames; ++i) writer.Write(TexturedFrame(i, seed));
  writer.Close();
}

// Mean absolute difference, over all frames and channels, between the
// decoded clip and the frames that were written.
double MeanAbsError(const std::string& path, uint32_t seed) {
  VideoInfo info;
  const std::vector<cv::Mat> frames = ReadVideoBgr(path, &info);
  EXPECT_EQ(static_cast<int>(frames.size()), kFrames);
  double sum = 0;
  for (int i = 0; i < static_cast<int>(frames.size()); ++i) {
    sum += cv::norm(frames[i], TexturedFrame(i, seed), cv::NORM_L1);
  }
  return sum / (static_cast<double>(kFrames) * kWidth * kHeight * 3);
}

std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(VideoWriter, LosslessRoundTripGivesBackTheExactFrames) {
  const TempDir dir;
  const std::string path = dir.File("clip.mp4");
  VideoEncodingOptions options;
  options.crf = 0;
  WriteClip(path, options, 11);
  ASSERT_TRUE(fs::is_regular_file(path));
  VideoInfo info;
  const std::vector<cv::Mat> frames = ReadVideoBgr(path, &info);
  ASSERT_EQ(static_cast<int>(frames.size()), kFrames);
  EXPECT_EQ(info.frame_count, kFrames);
  EXPECT_EQ(info.width, kWidth);
  EXPECT_EQ(info.height, kHeight);
  EXPECT_NEAR(info.fps, 30.0, 1e-6);
  for (int i = 0; i < kFrames; ++i) {
    ASSERT_EQ(frames[i].type(), CV_8UC3);
    EXPECT_EQ(cv::norm(frames[i], TexturedFrame(i, 11), cv::NORM_INF), 0.0) << "frame " << i;
  }
}

// The cache decodes a video once however many callers ask, concurrently or
// not, and gives back exactly what ReadVideoGrey decodes.
TEST(DecodedVideoCache, DecodesOnceAndSharesTheFrames) {
  const TempDir dir;
  const std::string path = dir.File("clip.mp4");
  VideoEncodingOptions options;
  options.crf = 0;
  WriteClip(path, options, 5);
  VideoInfo info;
  const std::vector<cv::Mat> direct = ReadVideoGrey(path, &info);

  DecodedVideoCache cache;
  std::vector<std::shared_ptr<const DecodedVideo>> got(4);
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i) threads.emplace_back([&, i] { got[i] = cache.Get(path, {}); });
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(cache.size(), 1);
  for (int i = 1; i < 4; ++i) EXPECT_EQ(got[i].get(), got[0].get());  // one decode, shared
  EXPECT_EQ(cache.Get(path, {}).get(), got[0].get());
  ASSERT_EQ(got[0]->grey_frames.size(), direct.size());
  EXPECT_EQ(got[0]->info.frame_count, info.frame_count);
  for (size_t i = 0; i < direct.size(); ++i) {
    EXPECT_EQ(cv::norm(got[0]->grey_frames[i], direct[i], cv::NORM_INF), 0.0) << "frame " << i;
  }
  // Another truncation rule is another entry.
  VideoReadOptions truncated;
  truncated.allow_truncated = true;
  EXPECT_NE(cache.Get(path, truncated).get(), got[0].get());
  EXPECT_EQ(cache.size(), 2);
}

TEST(DecodedVideoCache, AMissingVideoThrowsEveryTimeAndIsNotKept) {
  const TempDir dir;
  const std::string path = dir.File("missing.mp4");
  DecodedVideoCache cache;
  for (int attempt = 0; attempt < 2; ++attempt) {
    EXPECT_THAT(InputErrorText([&] { cache.Get(path, {}); }), HasSubstr("missing.mp4"));
  }
  EXPECT_EQ(cache.size(), 0);
}

TEST(VideoWriter, LossyRoundTripKeepsThePattern) {
  const TempDir dir;
  const std::string path = dir.File("clip.mp4");
  VideoEncodingOptions options;
  options.crf = 16;
  {
    VideoFileWriter writer(path, 30.0, cv::Size(kWidth, kHeight), options);
    for (int i = 0; i < kFrames; ++i) writer.Write(PatternFrame(i));
    writer.Close();
  }
  VideoInfo info;
  const std::vector<cv::Mat> frames = ReadVideoGrey(path, &info);
  ASSERT_EQ(static_cast<int>(frames.size()), kFrames);
  // Pixel centres are integers, so an 8 px square starting at column c has its
  // centroid at c + 3.5.
  for (int i = 0; i < kFrames; ++i) {
    const cv::Point2d c = BrightCentroid(frames[i]);
    EXPECT_NEAR(c.x, kSquareX0 + 4 * i + 0.5 * (kSquare - 1), 0.5) << "frame " << i;
    EXPECT_NEAR(c.y, kSquareY0 + 0.5 * (kSquare - 1), 0.5) << "frame " << i;
    // The YUV 4:2:0 conversion rounds, and BT.601 limited range maps a grey
    // level back to within a level or two.
    EXPECT_NEAR(frames[i].at<uint8_t>(2, 2), kBackground, 2) << "frame " << i;
    EXPECT_NEAR(frames[i].at<uint8_t>(kSquareY0 + 4, kSquareX0 + 4 * i + 4), kBright, 2)
        << "frame " << i;
  }
}

// The CRF reaches the encoder: a higher CRF gives a smaller file and a larger
// error on a texture the codec cannot code exactly.
TEST(VideoWriter, HigherCrfGivesSmallerFileAndLargerError) {
  const TempDir dir;
  const int crfs[] = {4, 23, 40};
  std::vector<uintmax_t> sizes;
  std::vector<double> errors;
  for (const int crf : crfs) {
    const std::string path = dir.File("crf" + std::to_string(crf) + ".mp4");
    VideoEncodingOptions options;
    options.crf = crf;
    WriteClip(path, options, 5);
    sizes.push_back(fs::file_size(path));
    errors.push_back(MeanAbsError(path, 5));
  }
  for (size_t k = 1; k < sizes.size(); ++k) {
    EXPECT_LT(sizes[k], sizes[k - 1]) << "crf " << crfs[k] << " vs " << crfs[k - 1];
    EXPECT_GT(errors[k], errors[k - 1]) << "crf " << crfs[k] << " vs " << crfs[k - 1];
  }
  // Uniform noise in a 61-level band: CRF 40 must have smoothed much of it away
  // (the band's own mean absolute deviation is about 15 levels).
  EXPECT_GT(errors.back(), 4.0);
}

TEST(VideoWriter, SameFramesGiveTheSameBytes) {
  const TempDir dir;
  VideoEncodingOptions options;
  options.crf = 18;
  WriteClip(dir.File("a.mp4"), options, 3);
  WriteClip(dir.File("b.mp4"), options, 3);
  const std::string a = FileBytes(dir.File("a.mp4"));
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == FileBytes(dir.File("b.mp4")));
  // A different frame gives different bytes (the comparison can fail).
  WriteClip(dir.File("c.mp4"), options, 4);
  EXPECT_FALSE(a == FileBytes(dir.File("c.mp4")));
}

TEST(VideoWriter, OddSizeNeedsLossless) {
  const TempDir dir;
  const cv::Size odd(kWidth + 1, kHeight);
  const std::string msg = InputErrorText(
      [&] { VideoFileWriter(dir.File("odd.mp4"), 30.0, odd, VideoEncodingOptions{}); });
  EXPECT_THAT(msg, HasSubstr(dir.File("odd.mp4")));
  EXPECT_THAT(msg, HasSubstr("even width and height"));
  EXPECT_FALSE(fs::exists(dir.File("odd.mp4")));
  VideoEncodingOptions lossless;
  lossless.crf = 0;
  VideoFileWriter writer(dir.File("odd0.mp4"), 30.0, odd, lossless);
  writer.Write(cv::Mat(odd, CV_8UC3, cv::Scalar(10, 20, 30)));
  writer.Close();
  VideoInfo info;
  const std::vector<cv::Mat> frames = ReadVideoBgr(dir.File("odd0.mp4"), &info);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(info.width, odd.width);
  EXPECT_EQ(cv::norm(frames[0], cv::Mat(odd, CV_8UC3, cv::Scalar(10, 20, 30)), cv::NORM_INF), 0);
}

TEST(VideoWriter, UnwritableDirectoryNamesTheFile) {
  const std::string path = "/proc/legotracker_cannot_write_here/clip.mp4";
  const std::string msg = InputErrorText(
      [&] { VideoFileWriter(path, 30.0, cv::Size(kWidth, kHeight), VideoEncodingOptions{}); });
  EXPECT_THAT(msg, HasSubstr("clip.mp4"));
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
