#include "eval/place/layout_search.h"

#include <gtest/gtest.h>

#include <pcg_random.hpp>

#include "sim/scene/scene.h"
#include "tracker/core/random_streams.h"

namespace lego {
namespace {

// A play whose release speed depends on v0 only: the prediction's sd is
// sqrt(g^T C g) with g = (0,0,0, 1,0,0, 0,0,0): how well a layout pins vx0.
PlacementPlay FlatPlay() {
  PlacementPlay p;
  p.d_release_speed.setZero();
  p.d_release_speed(0, 3) = 1;
  return p;
}

// Candidates with random positive information matrices (seeded), spread
// 10 m apart; candidates 0 and 1 share a mount (too close for one layout).
struct RandomViews {
  PlacementSpec spec;
  std::vector<PlacementCandidate> candidates;
  std::vector<PlacementPlay> plays;
  std::vector<std::vector<CandidateView>> views;
  RandomViews(int n, int blocks, uint64_t seed) {
    spec.blocks = blocks;
    spec.min_detections = 1;
    spec.min_fit_share = 1;
    spec.top = 5;
    pcg32 rng(seed, 5u);
    plays = {FlatPlay(), FlatPlay()};
    views.assign(plays.size(), std::vector<CandidateView>(n));
    for (int c = 0; c < n; ++c) {
      PlacementCandidate k;
      k.index = c;
      k.position_m = {c == 1 ? 0.0 : 10.0 * c, 0, 5};
      candidates.push_back(k);
      for (auto& play : views) {
        Eigen::Matrix<double, 9, 9> a;
        for (int i = 0; i < 9; ++i) {
          for (int j = 0; j < 9; ++j) a(i, j) = StandardNormal(rng);
        }
        play[c].information = 0.1 * a * a.transpose() * UniformRange(rng, 0.1, 2.0);
        play[c].expected_detections = 10;
        play[c].visible_frames = 10;
      }
    }
  }
};

// Oracle: exhaustive enumeration of every pair (an independent loop over
// all n (n - 1) / 2 layouts, compatible mounts only) finds the best layout;
// the greedy search with local moves must rank it first, and every layout
// it returns must keep the mounts apart.
TEST(LayoutSearch, FindsTheExhaustiveBestPair) {
  for (uint64_t seed : {1u, 2u, 3u, 4u}) {
    const RandomViews r(14, 2, seed);
    const LayoutPredictor predictor(r.spec, r.plays, r.views);
    double best = std::numeric_limits<double>::infinity();
    std::vector<int> best_pair;
    for (int a = 0; a < 14; ++a) {
      for (int b = a + 1; b < 14; ++b) {
        if ((r.candidates[a].position_m - r.candidates[b].position_m).norm() <
            r.spec.min_separation_m) {
          continue;
        }
        const double v = predictor.Predict({a, b}).objective;
        if (v < best) {
          best = v;
          best_pair = {a, b};
        }
      }
    }
    const auto ranked = SearchLayouts(r.spec, r.candidates, predictor, 1);
    ASSERT_FALSE(ranked.empty());
    EXPECT_EQ(ranked[0].candidates, best_pair) << "seed " << seed;
    EXPECT_DOUBLE_EQ(ranked[0].objective, best);
    for (size_t i = 1; i < ranked.size(); ++i) {
      EXPECT_LE(ranked[i - 1].objective, ranked[i].objective);
    }
    for (const auto& l : ranked) {
      EXPECT_FALSE(l.candidates[0] == 0 && l.candidates[1] == 1);  // same mount
    }
    // Results do not depend on the thread count.
    const auto two = SearchLayouts(r.spec, r.candidates, predictor, 2);
    ASSERT_EQ(two.size(), ranked.size());
    for (size_t i = 0; i < ranked.size(); ++i) EXPECT_EQ(two[i].candidates, ranked[i].candidates);
  }
}

// Oracle: with a pitcher-coverage floor, the exhaustive best among the pairs
// that hold a block seeing the pitcher (every third candidate) is ranked
// first, and no listed layout lacks such a block.
TEST(LayoutSearch, CoverageFloorsDecideFeasibility) {
  RandomViews r(12, 2, 11);
  r.spec.min_pitcher_coverage = 0.5;
  for (auto& play : r.views) {
    for (int c = 0; c < 12; ++c) play[c].pitcher_coverage = c % 3 == 0 ? 0.8 : 0.1;
  }
  const LayoutPredictor predictor(r.spec, r.plays, r.views);
  double best = std::numeric_limits<double>::infinity();
  std::vector<int> best_pair;
  for (int a = 0; a < 12; ++a) {
    for (int b = a + 1; b < 12; ++b) {
      if (a % 3 != 0 && b % 3 != 0) continue;
      if ((r.candidates[a].position_m - r.candidates[b].position_m).norm() <
          r.spec.min_separation_m) {
        continue;
      }
      const double v = predictor.Predict({a, b}).release_speed_rms_mph;
      if (v < best) {
        best = v;
        best_pair = {a, b};
      }
    }
  }
  EXPECT_FALSE(predictor.Predict({1, 2}).feasible);
  const auto ranked = SearchLayouts(r.spec, r.candidates, predictor, 1);
  ASSERT_FALSE(ranked.empty());
  EXPECT_EQ(ranked[0].candidates, best_pair);
  for (const auto& l : ranked) {
    if (l.feasible) {
      EXPECT_TRUE(l.candidates[0] % 3 == 0 || l.candidates[1] % 3 == 0);
    }
  }
}

// Oracle: adding a block adds information, so the best three-block layout
// predicts no more error than the best pair.
TEST(LayoutSearch, AThirdBlockNeverHurts) {
  const RandomViews pairs(10, 2, 9), triples(10, 3, 9);
  const LayoutPredictor p2(pairs.spec, pairs.plays, pairs.views);
  const LayoutPredictor p3(triples.spec, triples.plays, triples.views);
  const auto best2 = SearchLayouts(pairs.spec, pairs.candidates, p2, 1);
  const auto best3 = SearchLayouts(triples.spec, triples.candidates, p3, 1);
  ASSERT_FALSE(best2.empty());
  ASSERT_FALSE(best3.empty());
  EXPECT_EQ(best3[0].candidates.size(), 3u);
  EXPECT_LE(best3[0].objective, best2[0].objective);
}

}  // namespace
}  // namespace lego
