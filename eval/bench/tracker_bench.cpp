// Speed of the tracker's per-frame stages (Google Benchmark). Run:
//   build/release/lego_bench --benchmark_filter=Fmoc
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "tracker/fmoc.h"
#include "tracker/gbcv.h"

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

}  // namespace
}  // namespace lego

BENCHMARK_MAIN();
