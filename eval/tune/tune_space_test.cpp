#include "eval/tune/tune_space.h"

#include <gtest/gtest.h>

#include "tracker/core/input_error.h"

namespace lego {
namespace {

TuneParameter Real(double min, double max, bool log_scale = false) {
  TuneParameter p;
  p.option = "gbcv.confidence_threshold";
  p.min = min;
  p.max = max;
  p.log_scale = log_scale;
  return p;
}

TEST(TuneParameter, ValuesAtHandWorkedCoordinates) {
  EXPECT_DOUBLE_EQ(Real(2, 10).ValueAt(0.25).get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(Real(2, 10).ValueAt(1.0).get<double>(), 10.0);
  EXPECT_NEAR(Real(1, 100, true).ValueAt(0.5).get<double>(), 10.0, 1e-12);  // geometric mean
  TuneParameter i = Real(3, 12);
  i.type = TuneParameter::Type::kInt;
  EXPECT_EQ(i.ValueAt(0.5).get<int>(), 8);  // 7.5 rounds away from zero
  EXPECT_EQ(i.ValueAt(0.0).get<int>(), 3);
  TuneParameter c;
  c.type = TuneParameter::Type::kChoice;
  c.values = {"a", "b", "c"};
  EXPECT_EQ(c.ValueAt(0.0), "a");
  EXPECT_EQ(c.ValueAt(0.5), "b");
  EXPECT_EQ(c.ValueAt(1.0), "c");
}

TEST(TuneSpace, GridHasTheDeclaredPointsFirstParameterSlowest) {
  TuneSpace s;
  s.parameters = {Real(0, 1)};
  TuneParameter c;
  c.option = "fmoc.threshold";
  c.type = TuneParameter::Type::kChoice;
  c.values = {"mean_plus_sqrt_std", "mean_plus_std"};
  s.parameters.push_back(c);
  s.grid_steps = 3;
  const auto g = s.GridPoints();
  const std::vector<std::vector<double>> expected = {{0, 0.25},   {0, 0.75}, {0.5, 0.25},
                                                     {0.5, 0.75}, {1, 0.25}, {1, 0.75}};
  EXPECT_EQ(g, expected);
  const nlohmann::json overlay = s.OverlayAt(g[3]);
  EXPECT_DOUBLE_EQ(overlay["gbcv"]["confidence_threshold"].get<double>(), 0.5);
  EXPECT_EQ(overlay["fmoc"]["threshold"], "mean_plus_std");
}

TEST(TuneSpace, RandomPointsAreSeededAndInTheCube) {
  TuneSpace s;
  s.parameters = {Real(0, 1), Real(0, 1)};
  const auto a = s.RandomPoints(50, 7), b = s.RandomPoints(50, 7), c = s.RandomPoints(50, 8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  double mean = 0;
  for (const auto& p : a) {
    ASSERT_EQ(p.size(), 2u);
    for (double x : p) {
      EXPECT_GE(x, 0.0);
      EXPECT_LT(x, 1.0);
      mean += x / 100;
    }
  }
  // 100 uniform draws: mean 0.5 with standard error 0.029; 5 sigma.
  EXPECT_NEAR(mean, 0.5, 0.145);
}

TEST(TuneSpace, ParsesAFileAndNamesBadFields) {
  const nlohmann::json good = {
      {"format", "legotracker.tune_space/1"},
      {"parameters",
       {{{"option", "fmoc.min_level"}, {"type", "real"}, {"min", 4}, {"max", 20}, {"scale", "log"}},
        {{"option", "fmoc.min_area_px"}, {"type", "int"}, {"min", 3}, {"max", 12}}}},
      {"objective", {{"ball_f1", 1.0}, {"per_frame_ms", -0.01}}}};
  const TuneSpace s = TuneSpaceFromJson(good, "space.json");
  ASSERT_EQ(s.parameters.size(), 2u);
  EXPECT_TRUE(s.parameters[0].log_scale);
  EXPECT_EQ(s.objective.size(), 2u);
  auto where = [&](nlohmann::json doc) {
    try {
      TuneSpaceFromJson(doc, "space.json");
    } catch (const InputError& e) {
      return e.where();
    }
    return std::string("no error");
  };
  nlohmann::json bad = good;
  bad["parameters"][1]["option"] = "fmoc.min_area";  // no such option
  EXPECT_NE(where(bad).find("/parameters/1"), std::string::npos) << where(bad);
  bad = good;
  bad["parameters"][0]["max"] = 2;  // below min
  EXPECT_EQ(where(bad), "space.json:/parameters/0/max");
  bad = good;
  bad["parameters"][1]["min"] = -3;  // fmoc.min_area_px must be >= 1
  EXPECT_NE(where(bad).find("/parameters/1"), std::string::npos) << where(bad);
  bad = good;
  bad["objective"] = nlohmann::json::object();
  EXPECT_EQ(where(bad), "space.json:/objective");
}

}  // namespace
}  // namespace lego
