#include "eval/place/layout_prediction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <pcg_random.hpp>

#include "eval/place/layout_search.h"
#include "sim/render/render_job.h"
#include "sim/render/renderer.h"
#include "sim/scene/play.h"
#include "sim/scene/scene.h"
#include "tracker/core/random_streams.h"
#include "tracker/core/units.h"
#include "tracker/fit3d/pitchfx_fit.h"

namespace lego {
namespace {

// A model with one populated cell: every visible frame is detected with a
// per-axis sd of sigma_px.
DetectionErrorModel OneCellModel(double sigma_px) {
  DetectionErrorModel m;
  m.radius_edges_px = {0, 100};
  m.blur_edges_px = {0, 1000};
  m.min_samples = 1;
  m.cells = {{{100, 100, sigma_px, 1.0}}};
  return m;
}

PlacementSpec TwoCameraSpec(double sigma_px, int plays) {
  PlacementSpec spec;
  spec.family = "default";
  spec.family_doc = nlohmann::json::parse(EmbeddedDefaultSceneText());
  spec.seed = 7;
  spec.count = plays;
  spec.detection_errors = OneCellModel(sigma_px);
  PlacementCameraModel model;
  model.name = "cam";
  model.hfov_range_deg = std::array<double, 2>{10, 60};
  spec.cameras = {model};
  return spec;
}

std::vector<PlacementCandidate> Candidates(const PlacementSpec& spec,
                                           const std::vector<Eigen::Vector3d>& positions) {
  std::vector<PlacementCandidate> out;
  for (const Eigen::Vector3d& p : positions) {
    PlacementCandidate c;
    c.index = static_cast<int>(out.size());
    c.position_m = p;
    c.camera = *AimedCamera(spec, spec.cameras[0], p, "c" + std::to_string(c.index));
    out.push_back(c);
  }
  return out;
}

// Oracle: a Monte Carlo of the real multi-block fit. The ball of a sampled
// play is projected into two cameras at every frame of its flight in which
// it is in the image and not hidden (selected here through the renderer's
// visibility rays, independently of the predictor), Gaussian noise of
// sigma px is added per axis, and FitPitchFx (Huber at 2 px: quadratic for
// this noise) fits each of 300 noisy copies. The spread of its release
// speeds must be the sd that the predictor propagates through the
// information matrix (sampling error of an sd from 300 draws: about 4 %).
TEST(LayoutPrediction, ReleaseSpeedSdMatchesAMonteCarloOfTheRealFit) {
  constexpr double kSigmaPx = 0.8;
  const PlacementSpec spec = TwoCameraSpec(kSigmaPx, 1);
  const auto plays = SamplePlacementPlays(spec, 1);
  const auto candidates = Candidates(spec, {{0.6, -30.0, 14.0}, {26.0, 8.0, 10.0}});
  const auto views = ComputeCandidateViews(spec, plays, candidates, 1);
  const LayoutPredictor predictor(spec, plays, views);
  const LayoutPrediction predicted = predictor.Predict({0, 1});
  ASSERT_TRUE(predicted.feasible);

  const Scene scene = ParseScene(plays[0].scene, "play");
  const Play play(scene);
  const StadiumRenderer renderer(scene.stadium, scene.render, scene.seed);
  const auto spheres = PlaySpheres(play, scene.flight.ball_radius_m);
  const auto bodies = PlayBodies(play);
  std::vector<Camera> cams;
  std::vector<BlockObservation> truth_obs;
  for (int c = 0; c < 2; ++c) {
    const Camera& cam = candidates[c].camera;
    cams.push_back(cam);
    int visible = 0;
    for (int f = 0; cam.FrameOpenTime(f) + cam.shutter_s <= play.BallInFlightUntil(); ++f) {
      if (cam.FrameOpenTime(f) < play.ReleaseTime()) continue;
      const double t = cam.FrameMidTime(f);
      const Eigen::Vector3d ball = play.BallAt(t);
      const auto v = renderer.PointsVisible(cam, f, t, {ball}, {scene.flight.ball_radius_m},
                                            spheres, bodies)[0];
      if (!v.visible()) continue;
      truth_obs.push_back({c, t, *cam.ProjectToPixel(ball)});
      ++visible;
    }
    EXPECT_EQ(visible, views[0][c].visible_frames) << c;
  }
  pcg32 rng(20261222u, 18u);
  constexpr int kTrials = 300;
  double sum = 0, sum_sq = 0;
  int fitted = 0;
  PitchFxFitOptions options;
  options.compute_covariance = false;
  for (int k = 0; k < kTrials; ++k) {
    std::vector<BlockObservation> obs = truth_obs;
    for (BlockObservation& o : obs) {
      o.pixel += kSigmaPx * Eigen::Vector2d(StandardNormal(rng), StandardNormal(rng));
    }
    const PitchFxFitResult fit = FitPitchFx(obs, cams, options);
    if (!fit.ok) continue;
    const double e = MpsToMph(fit.release_speed_mps - plays[0].true_release_speed_mps);
    sum += e;
    sum_sq += e * e;
    ++fitted;
  }
  ASSERT_EQ(fitted, kTrials);
  const double mean = sum / fitted;
  const double sd = std::sqrt(sum_sq / fitted - mean * mean);
  EXPECT_NEAR(predicted.release_speed_sd_mph / sd, 1.0, 0.12)
      << "predicted " << predicted.release_speed_sd_mph << " Monte Carlo " << sd;
  // The noise-free fit's error is the model bias the predictor adds (the
  // constant-acceleration model at 54 ft against the true release speed);
  // the Monte Carlo mean is that bias plus noise of sd / sqrt(N).
  const PitchFxFitResult exact = FitPitchFx(truth_obs, cams, options);
  ASSERT_TRUE(exact.ok);
  const double exact_bias = MpsToMph(exact.release_speed_mps - plays[0].true_release_speed_mps);
  EXPECT_NEAR(predicted.release_speed_bias_rms_mph, std::abs(exact_bias), 0.03)
      << "exact-data fit error " << exact_bias;
  EXPECT_NEAR(mean, exact_bias, 4 * sd / std::sqrt(kTrials));
}

// Oracle: an sd scales with the 2D error (the information is 1 / sigma^2),
// and a block that never sees the ball makes a layout that cannot fit.
TEST(LayoutPrediction, ScalesWithSigmaAndNeedsEveryBlock) {
  const auto plays = SamplePlacementPlays(TwoCameraSpec(0.5, 2), 1);
  const std::vector<Eigen::Vector3d> positions = {
      {0.6, -30.0, 14.0}, {26.0, 8.0, 10.0}, {0.0, 60.0, -5.0}};  // the last under the field
  double sd[2];
  for (int k = 0; k < 2; ++k) {
    const PlacementSpec spec = TwoCameraSpec(k == 0 ? 0.5 : 1.5, 2);
    const auto candidates = Candidates(spec, positions);
    const auto views = ComputeCandidateViews(spec, plays, candidates, 1);
    const LayoutPredictor predictor(spec, plays, views);
    sd[k] = predictor.Predict({0, 1}).release_speed_sd_mph;
    EXPECT_EQ(views[0][2].visible_frames, 0);
    const LayoutPrediction blind = predictor.Predict({0, 2});
    EXPECT_FALSE(blind.feasible);
    EXPECT_EQ(blind.fit_share, 0.0);
  }
  EXPECT_NEAR(sd[1] / sd[0], 3.0, 1e-6);
}

TEST(LayoutPrediction, SameViewsForAnyThreadCount) {
  const PlacementSpec spec = TwoCameraSpec(0.5, 3);
  const auto plays = SamplePlacementPlays(spec, 2);
  const auto candidates = Candidates(spec, {{0.6, -30.0, 14.0}, {26.0, 8.0, 10.0}});
  const auto one = ComputeCandidateViews(spec, plays, candidates, 1);
  const auto two = ComputeCandidateViews(spec, plays, candidates, 2);
  for (size_t p = 0; p < plays.size(); ++p) {
    for (size_t c = 0; c < candidates.size(); ++c) {
      EXPECT_EQ(one[p][c].information, two[p][c].information);
      EXPECT_EQ(one[p][c].pitcher_coverage, two[p][c].pitcher_coverage);
    }
  }
}

}  // namespace
}  // namespace lego
