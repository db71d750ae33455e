// Speed of the tracker's per-frame stages (Google Benchmark). Run:
//   build/release/lego_bench --benchmark_filter=Fmoc
#include <benchmark/benchmark.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "tracker/ball/fmoc.h"
#include "tracker/ball/gbcv.h"
#include "tracker/players/joint_trajectory.h"
#include "tracker/players/player_localization.h"

namespace lego {
namespace {

// A 960x540 clip: Gaussian noise on mid-grey with a bright disc crossing it.
std::vector<cv::Mat> SyntheticClip(int frames) {
  std::vector<cv::Mat> clip;
  cv::RNG rng(6);
  for (int t = 0; t < frames; ++t) {
    cv::Mat img(540, 960, CV_8UC1);
    rng.fill(img, cv::RNG::NORMAL, 128, 2);
    cv::circle(img, cv::Point(100 + 20 * t, 200), 3, cv::Scalar(220), cv::FILLED);
    clip.push_back(img);
  }
  return clip;
}

void BM_FmocPush960x540(benchmark::State& state) {
  const std::vector<cv::Mat> clip = SyntheticClip(32);
  size_t i = 0;
  FmocDetector detector{FmocOptions()};
  for (auto _ : state) {
    benchmark::DoNotOptimize(detector.Push(clip[i++ % clip.size()]));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FmocPush960x540)->Unit(benchmark::kMillisecond);

void BM_GbcvTrackBall(benchmark::State& state) {
  const std::vector<std::vector<MotionCandidate>> candidates =
      DetectMotionCandidates(SyntheticClip(40), FmocOptions());
  for (auto _ : state) benchmark::DoNotOptimize(TrackBall(candidates, GbcvOptions()));
}
BENCHMARK(BM_GbcvTrackBall)->Unit(benchmark::kMicrosecond);

// 6 people a frame (pitcher or batter among catcher, umpire, fielders,
// spectators), each a full COCO-18 pose in a 60 x 150 px box.
std::vector<PoseFrame> SyntheticPoses(int frames) {
  std::vector<PoseFrame> poses(frames);
  for (int n = 0; n < frames; ++n) {
    poses[n].frame = n;
    for (int p = 0; p < 6; ++p) {
      const double cx = 100 + 150 * p + 10 * std::sin(0.1 * n);
      PersonPose person;
      for (int j = 0; j < kNumCocoJoints; ++j) {
        person.joints[j].px = {cx - 30 + 60.0 * (j % 3) / 2,
                               100 + 150.0 * j / (kNumCocoJoints - 1)};
        person.joints[j].confidence = 0.8;
      }
      poses[n].people.push_back(person);
    }
  }
  return poses;
}

// Per frame: compare with FMO-C's milliseconds per frame above.
void BM_LocalizePlayerPerFrame(benchmark::State& state) {
  const std::vector<PoseFrame> poses = SyntheticPoses(1000);
  for (auto _ : state) benchmark::DoNotOptimize(LocalizePlayer(poses, {70, 100, 130, 250}, 0));
  state.SetItemsProcessed(state.iterations() * 1000);
}
BENCHMARK(BM_LocalizePlayerPerFrame)->Unit(benchmark::kMicrosecond);

void BM_JointTrajectoryPerFrame(benchmark::State& state) {
  const LocalizedTrack track = LocalizePlayer(SyntheticPoses(1000), {70, 100, 130, 250}, 0);
  for (auto _ : state) benchmark::DoNotOptimize(BuildJointTrajectory(track, 120));
  state.SetItemsProcessed(state.iterations() * 1000);
}
BENCHMARK(BM_JointTrajectoryPerFrame)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace lego

BENCHMARK_MAIN();
