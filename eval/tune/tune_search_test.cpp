#include "eval/tune/tune_search.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tracker/core/input_error.h"

namespace lego {
namespace {

TuneSpace UnitSquare() {
  TuneSpace s;
  for (const char* o : {"gbcv.confidence_threshold", "gbcv.min_dist_px"}) {
    TuneParameter p;
    p.option = o;
    s.parameters.push_back(p);
  }
  s.grid_steps = 3;
  return s;
}

TEST(TuneSearch, GridAndRandomEvaluateTheDeclaredPointsInOrder) {
  const TuneSpace s = UnitSquare();
  std::vector<std::vector<double>> asked;
  auto f = [&](const std::vector<double>& x) {
    asked.push_back(x);
    return x[0] + x[1];
  };
  const auto grid = RunTuneSearch(s, TuneMethod::kGrid, 100, 1, {0.5, 0.5}, f);
  EXPECT_EQ(asked, s.GridPoints());
  ASSERT_EQ(grid.size(), 9u);
  EXPECT_DOUBLE_EQ(grid[8].objective, 2.0);
  asked.clear();
  const auto random = RunTuneSearch(s, TuneMethod::kRandom, 12, 5, {0.5, 0.5}, f);
  EXPECT_EQ(asked, s.RandomPoints(12, 5));
  EXPECT_EQ(random.size(), 12u);
  asked.clear();
  EXPECT_EQ(RunTuneSearch(s, TuneMethod::kGrid, 4, 1, {0.5, 0.5}, f).size(), 4u);  // capped
  EXPECT_THROW(RunTuneSearch(s, TuneMethod::kGrid, 0, 1, {0.5, 0.5}, f), InputError);
}

TEST(TuneSearch, NloptFindsTheMaximumOfAKnownFunction) {
  // A smooth bowl with its top at (0.3, 0.7), inside the cube.
  auto bowl = [](const std::vector<double>& x) {
    return 1.0 - std::pow(x[0] - 0.3, 2) - 2 * std::pow(x[1] - 0.7, 2);
  };
  const auto trials = RunTuneSearch(UnitSquare(), TuneMethod::kNlopt, 200, 1, {0.5, 0.5}, bowl);
  ASSERT_FALSE(trials.empty());
  EXPECT_LE(trials.size(), 200u);
  const TuneTrial* best = &trials[0];
  for (const auto& t : trials) {
    if (t.objective > best->objective) best = &t;
  }
  EXPECT_NEAR(best->point[0], 0.3, 1e-3);
  EXPECT_NEAR(best->point[1], 0.7, 1e-3);
  EXPECT_NEAR(best->objective, 1.0, 1e-6);
  // One dimension goes through Sbplx; the maximum at the bound 1 is found.
  TuneSpace one = UnitSquare();
  one.parameters.resize(1);
  const auto t1 = RunTuneSearch(one, TuneMethod::kNlopt, 100, 1, {0.5},
                                [](const std::vector<double>& x) { return x[0]; });
  double top = 0;
  for (const auto& t : t1) top = std::max(top, t.point[0]);
  EXPECT_NEAR(top, 1.0, 1e-3);
}

TEST(TuneSearch, NloptStopsAtTheTrialBudgetAndPassesErrorsOn) {
  int calls = 0;
  auto flat = [&](const std::vector<double>& x) {
    ++calls;
    return -std::abs(x[0] - 0.123) - std::abs(x[1] - 0.987);  // not smooth: slow
  };
  EXPECT_LE(RunTuneSearch(UnitSquare(), TuneMethod::kNlopt, 7, 1, {0.5, 0.5}, flat).size(), 7u);
  EXPECT_LE(calls, 7);
  auto failing = [](const std::vector<double>&) -> double { throw InputError("x", "bad"); };
  EXPECT_THROW(RunTuneSearch(UnitSquare(), TuneMethod::kNlopt, 5, 1, {0.5, 0.5}, failing),
               InputError);
  EXPECT_THROW(TuneMethodFromName("annealing"), InputError);
}

}  // namespace
}  // namespace lego
