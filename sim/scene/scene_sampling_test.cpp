#include "sim/scene/scene_sampling.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "tracker/core/input_error.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

constexpr int kDraws = 20000;
constexpr uint64_t kSeed = 20240611;

// A minimal scene document with `pitch` as given.
json SceneWith(const json& pitch) {
  return {{"format", "legotracker.scene/1"}, {"seed", 1}, {"duration_s", 0.9}, {"pitch", pitch}};
}

// The draws of /pitch/<key> over indices 0 .. n-1.
std::vector<json> DrawsOf(const json& scene, const std::string& key, int n = kDraws) {
  std::vector<json> out;
  out.reserve(n);
  for (int i = 0; i < n; ++i) {
    out.push_back(SampleConcreteScene(scene, kSeed, i, "s.json").at("pitch").at(key));
  }
  return out;
}

std::vector<double> Numbers(const std::vector<json>& values) {
  std::vector<double> out;
  for (const auto& v : values) {
    EXPECT_TRUE(v.is_number_float()) << v.dump();
    out.push_back(v.get<double>());
  }
  return out;
}

double Mean(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v;
  return s / x.size();
}

double Variance(const std::vector<double>& x) {  // unbiased
  const double m = Mean(x);
  double s = 0;
  for (double v : x) s += (v - m) * (v - m);
  return s / (x.size() - 1);
}

// Message of the InputError `f` throws ("" and a test failure if none).
template <typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError thrown";
  return "";
}

TEST(SceneSamplingTest, UniformMeanAndVarianceMatchTheory) {
  const double a = 88, b = 97;
  const auto x = Numbers(
      DrawsOf(SceneWith({{"release_speed_mph", {{"uniform", {a, b}}}}}), "release_speed_mph"));
  const double w = b - a;
  // Mean: SE = sqrt(var / n). Sample variance of U(a, b): var of (X-mu)^2 is
  // mu4 - sigma^4 = w^4/80 - w^4/144 = w^4/180.
  EXPECT_NEAR(Mean(x), 0.5 * (a + b), 3 * std::sqrt(w * w / 12 / kDraws));
  EXPECT_NEAR(Variance(x), w * w / 12, 3 * w * w / std::sqrt(180.0 * kDraws));
  for (double v : x) {
    EXPECT_GE(v, a);
    EXPECT_LT(v, b);
  }
}

TEST(SceneSamplingTest, UniformWithEqualBoundsGivesTheBound) {
  const json out = SampleConcreteScene(SceneWith({{"v", {{"uniform", {3, 3}}}}}), kSeed, 0, "s");
  EXPECT_EQ(out["pitch"]["v"], json(3.0));
}

TEST(SceneSamplingTest, NormalMeanSigmaAndShapeMatchTheory) {
  const double mu = 2283, sigma = 150;
  const auto x = Numbers(DrawsOf(SceneWith({{"spin_rpm", {{"normal", {mu, sigma}}}}}), "spin_rpm"));
  EXPECT_NEAR(Mean(x), mu, 3 * sigma / std::sqrt(kDraws));
  // SE of the sample standard deviation of a normal: sigma / sqrt(2 n).
  EXPECT_NEAR(std::sqrt(Variance(x)), sigma, 3 * sigma / std::sqrt(2.0 * kDraws));
  // Shape: P(|Z| < 1) = 0.682689, P(|Z| < 2) = 0.954500 (tables).
  for (const auto& [k, p] : std::map<double, double>{{1.0, 0.682689}, {2.0, 0.954500}}) {
    int inside = 0;
    for (double v : x) inside += std::abs(v - mu) < k * sigma;
    EXPECT_NEAR(static_cast<double>(inside) / kDraws, p, 3 * std::sqrt(p * (1 - p) / kDraws))
        << "k = " << k;
  }
}

TEST(SceneSamplingTest, TruncatedNormalStaysInBoundsAndMatchesHalfNormal) {
  // Bounds far in the tail of N(3, 1): about 0.6% of draws land there.
  const auto tail = Numbers(
      DrawsOf(SceneWith({{"t", {{"normal", {3, 1}}, {"min", -0.5}, {"max", 0.5}}}}), "t", 2000));
  for (double v : tail) {
    EXPECT_GE(v, -0.5);
    EXPECT_LE(v, 0.5);
  }
  // N(0, 1) cut at 0 (and far above) is the half-normal: mean sqrt(2/pi),
  // variance 1 - 2/pi.
  const auto half =
      Numbers(DrawsOf(SceneWith({{"h", {{"normal", {0, 1}}, {"min", 0}, {"max", 40}}}}), "h"));
  for (double v : half) EXPECT_GE(v, 0);
  const double var = 1 - 2 / kPi;
  EXPECT_NEAR(Mean(half), std::sqrt(2 / kPi), 3 * std::sqrt(var / kDraws));
  EXPECT_NEAR(Variance(half), var, 0.02);
}

TEST(SceneSamplingTest, NormalWithZeroSigmaGivesMu) {
  const json out = SampleConcreteScene(
      SceneWith({{"a", {{"normal", {5, 0}}}}, {"b", {{"normal", {5, 0}}, {"min", 5}, {"max", 6}}}}),
      kSeed, 0, "s");
  EXPECT_EQ(out["pitch"]["a"], json(5.0));
  EXPECT_EQ(out["pitch"]["b"], json(5.0));
}

// Pearson chi-square of observed counts against expected probabilities.
double ChiSquare(const std::map<std::string, int>& counts, const std::map<std::string, double>& p,
                 int n) {
  double chi2 = 0;
  for (const auto& [value, prob] : p) {
    const double expected = prob * n;
    const auto it = counts.find(value);
    const double observed = it == counts.end() ? 0 : it->second;
    chi2 += (observed - expected) * (observed - expected) / expected;
  }
  return chi2;
}

std::map<std::string, int> Counts(const std::vector<json>& values) {
  std::map<std::string, int> counts;
  for (const auto& v : values) ++counts[v.get<std::string>()];
  return counts;
}

TEST(SceneSamplingTest, WeightedChoiceFrequenciesMatchWeights) {
  const json node = {{"choice", {"FF", "SI", "SL", "KN", "CU"}}, {"weights", {1, 2, 3, 0, 4}}};
  const auto counts = Counts(DrawsOf(SceneWith({{"type", node}}), "type"));
  EXPECT_EQ(counts.count("KN"), 0u) << "a zero weight is never chosen";
  const double chi2 =
      ChiSquare(counts, {{"FF", 0.1}, {"SI", 0.2}, {"SL", 0.3}, {"CU", 0.4}}, kDraws);
  // 3 degrees of freedom: the 0.999 quantile is 16.27.
  EXPECT_LT(chi2, 16.27);
}

TEST(SceneSamplingTest, UniformIntGivesEveryIntegerInRangeEquallyOften) {
  // 7 outcomes; chi-square with 6 degrees of freedom, 0.999 quantile 22.46.
  std::map<std::string, int> counts;
  for (const json& v : DrawsOf(SceneWith({{"id", {{"uniform_int", {-2, 4}}}}}), "id")) {
    ASSERT_TRUE(v.is_number_integer()) << v.dump();
    ASSERT_GE(v.get<int>(), -2);
    ASSERT_LE(v.get<int>(), 4);
    ++counts[v.dump()];
  }
  std::map<std::string, double> expected;
  for (int k = -2; k <= 4; ++k) expected[std::to_string(k)] = 1.0 / 7;
  EXPECT_LT(ChiSquare(counts, expected, kDraws), 22.46);
}

TEST(SceneSamplingTest, UniformIntRejectsNonIntegersAndReversedBounds) {
  for (const json& bad : {json::array({1.5, 3}), json::array({4, 3}), json::array({1}),
                          json::array({0, int64_t{1} << 33})}) {
    const std::string message = ErrorOf([&] {
      SampleConcreteScene(SceneWith({{"id", {{"uniform_int", bad}}}}), kSeed, 0, "s.json");
    });
    EXPECT_THAT(message, HasSubstr("s.json:/pitch/id/uniform_int")) << bad.dump();
    EXPECT_THAT(message, HasSubstr("two integers")) << bad.dump();
  }
}

TEST(SceneSamplingTest, PlainChoiceIsUniform) {
  const auto counts =
      Counts(DrawsOf(SceneWith({{"type", {{"choice", {"FF", "SI", "SL", "CU"}}}}}), "type"));
  EXPECT_LT(ChiSquare(counts, {{"FF", 0.25}, {"SI", 0.25}, {"SL", 0.25}, {"CU", 0.25}}, kDraws),
            16.27);
}

TEST(SceneSamplingTest, ChoiceReturnsValuesAsWritten) {
  const json values = {7, "x", nullptr, true, json::array({1, 2}), json::object({{"k", "v"}})};
  std::set<std::string> seen;
  for (const auto& v : DrawsOf(SceneWith({{"c", {{"choice", values}}}}), "c", 500)) {
    seen.insert(v.dump());
  }
  std::set<std::string> expected;
  for (const auto& v : values) expected.insert(v.dump());
  EXPECT_EQ(seen, expected);
}

TEST(SceneSamplingTest, SameInputsGiveIdenticalBytesAndIndicesDiffer) {
  const json scene = SceneWith({{"release_speed_mph", {{"uniform", {88, 97}}}},
                                {"type", {{"choice", {"FF", "SL"}}}},
                                {"spin_rpm", {{"normal", {2300, 100}}}}});
  const std::string a = SampleConcreteScene(scene, kSeed, 3, "s.json").dump();
  EXPECT_EQ(a, SampleConcreteScene(json::parse(scene.dump()), kSeed, 3, "s.json").dump());
  EXPECT_NE(a, SampleConcreteScene(scene, kSeed, 4, "s.json").dump());
  EXPECT_NE(a, SampleConcreteScene(scene, kSeed + 1, 3, "s.json").dump());
}

TEST(SceneSamplingTest, AddingOrChangingANodeElsewhereKeepsOtherDraws) {
  const json base = SceneWith({{"release_speed_mph", {{"uniform", {88, 97}}}}});
  json more = base;
  more["weather"] = {{"temperature_c", {{"normal", {20, 5}}}}};
  more["pitch"]["spin_rpm"] = {{"normal", {2300, 100}}};
  more["pitch"]["aaa"] = {{"choice", {1, 2, 3}}};
  json changed = base;
  changed["pitch"]["zzz"] = {{"uniform", {0, 1}}};
  for (int i = 0; i < 50; ++i) {
    const json x = SampleConcreteScene(base, kSeed, i, "s")["pitch"]["release_speed_mph"];
    EXPECT_EQ(x, SampleConcreteScene(more, kSeed, i, "s")["pitch"]["release_speed_mph"]);
    EXPECT_EQ(x, SampleConcreteScene(changed, kSeed, i, "s")["pitch"]["release_speed_mph"]);
  }
}

TEST(SceneSamplingTest, NodesWithEqualParametersDrawIndependently) {
  const json scene = SceneWith({{"a", {{"uniform", {0, 1}}}}, {"b", {{"uniform", {0, 1}}}}});
  std::vector<double> a, b;
  for (int i = 0; i < kDraws; ++i) {
    const json p = SampleConcreteScene(scene, kSeed, i, "s")["pitch"];
    a.push_back(p["a"].get<double>());
    b.push_back(p["b"].get<double>());
  }
  const double ma = Mean(a), mb = Mean(b);
  double sab = 0;
  for (int i = 0; i < kDraws; ++i) sab += (a[i] - ma) * (b[i] - mb);
  const double r = sab / (kDraws - 1) / std::sqrt(Variance(a) * Variance(b));
  EXPECT_LT(std::abs(r), 4 / std::sqrt(kDraws));  // SE of r under independence: 1/sqrt(n)
}

TEST(SceneSamplingTest, NestedChoicesOfObjectsAreExpanded) {
  const json fast = {{"type", "FF"}, {"release_speed_mph", {{"uniform", {92, 99}}}}};
  const json slow = {{"type", {{"choice", {"CU", "CH"}}}},
                     {"release_speed_mph", {{"normal", {78, 3}}, {"min", 70}, {"max", 84}}},
                     {"arr", json::array({{{"uniform", {0, 1}}}, 5})}};
  const json scene = SceneWith({{"p", {{"choice", {fast, slow}}}}});
  EXPECT_TRUE(ContainsDistribution(scene));
  std::set<std::string> types;
  for (int i = 0; i < 200; ++i) {
    const json out = SampleConcreteScene(scene, kSeed, i, "s");
    ASSERT_FALSE(ContainsDistribution(out)) << out.dump();
    const json& p = out["pitch"]["p"];
    const std::string type = p["type"].get<std::string>();
    types.insert(type);
    const double v = p["release_speed_mph"].get<double>();
    if (type == "FF") {
      EXPECT_GE(v, 92);
      EXPECT_LT(v, 99);
      EXPECT_EQ(p.size(), 2u);
    } else {
      EXPECT_GE(v, 70);
      EXPECT_LE(v, 84);
      ASSERT_TRUE(p["arr"].is_array());
      EXPECT_TRUE(p["arr"][0].is_number_float());
      EXPECT_EQ(p["arr"][1], json(5));
    }
  }
  EXPECT_EQ(types, (std::set<std::string>{"FF", "CU", "CH"}));
}

TEST(SceneSamplingTest, OnlyExactKeySetsAreDistributions) {
  const json not_dists = {
      {"a", {{"uniform", {1, 2}}, {"note", "x"}}},
      {"b", {{"normal", {0, 1}}, {"min", 0}}},
      {"c", {{"weights", {1}}}},
      {"d", {{"choice", {1}}, {"weights", {1}}, {"min", 0}}},
  };
  EXPECT_FALSE(ContainsDistribution(not_dists));
  const json scene = SceneWith(not_dists);
  const json out = SampleConcreteScene(scene, kSeed, 0, "s");
  EXPECT_EQ(out["pitch"], scene["pitch"]);
  EXPECT_TRUE(IsDistributionNode({{"normal", {0, 1}}, {"min", 0}, {"max", 1}}));
  EXPECT_TRUE(IsDistributionNode({{"choice", {1}}, {"weights", {1}}}));
  EXPECT_FALSE(IsDistributionNode(json::array({json::object({{"uniform", {1, 2}}})})));
  EXPECT_TRUE(ContainsDistribution(json::array({json::object({{"uniform", {1, 2}}})})));
}

TEST(SceneSamplingTest, SetsSeedKeepsFormatAndRecordsOrigin) {
  const json scene = SceneWith({{"v", {{"uniform", {0, 1}}}}});
  std::set<uint64_t> seeds;
  for (int i = 0; i < 100; ++i) {
    const json out = SampleConcreteScene(scene, kSeed, i, "dir/s.json");
    EXPECT_EQ(out["format"], "legotracker.scene/1");
    EXPECT_EQ(out["duration_s"], json(0.9));
    const uint64_t s = out["seed"].get<uint64_t>();
    EXPECT_EQ(s, SampledSceneSeed(kSeed, i));
    EXPECT_LE(s, static_cast<uint64_t>(INT_MAX));
    seeds.insert(s);
    EXPECT_EQ(out["sampled_from"], json({{"file", "dir/s.json"}, {"seed", kSeed}, {"index", i}}));
  }
  EXPECT_EQ(seeds.size(), 100u);
  EXPECT_NE(SampledSceneSeed(1, 0), SampledSceneSeed(2, 0));
}

TEST(SceneSamplingTest, ErrorsNameFileAndPath) {
  auto error = [](const json& node) {
    return ErrorOf([&] {
      SampleConcreteScene(SceneWith({{"release_speed_mph", node}}), kSeed, 0, "play.json");
    });
  };
  const std::string where = "play.json:/pitch/release_speed_mph";
  EXPECT_THAT(error({{"uniform", {97, 88}}}),
              HasSubstr(where + "/uniform: expected [a, b] with a <= b"));
  EXPECT_THAT(error({{"uniform", {1, 2, 3}}}), HasSubstr(where + "/uniform: expected [a, b]"));
  EXPECT_THAT(error({{"uniform", 5}}), HasSubstr(where + "/uniform: expected [a, b]"));
  EXPECT_THAT(error({{"uniform", {1, "2"}}}), HasSubstr(where + "/uniform/1: expected a finite"));
  EXPECT_THAT(error({{"normal", {90, -1}}}),
              HasSubstr(where + "/normal: expected [mu, sigma] with sigma >= 0"));
  EXPECT_THAT(error({{"normal", {90, 1}}, {"min", 95}, {"max", 91}}),
              HasSubstr(where + "/max: expected max >= min"));
  EXPECT_THAT(error({{"normal", {0, 1}}, {"min", 50}, {"max", 51}}),
              HasSubstr(where + ": no draw of normal"));
  EXPECT_THAT(error({{"normal", {0, 0}}, {"min", 1}, {"max", 2}}), HasSubstr(where + ": no draw"));
  EXPECT_THAT(error({{"choice", json::array()}}),
              HasSubstr(where + "/choice: expected a non-empty array"));
  EXPECT_THAT(error({{"choice", "FF"}}), HasSubstr(where + "/choice: expected a non-empty array"));
  EXPECT_THAT(error({{"choice", {1, 2}}, {"weights", {1}}}),
              HasSubstr(where + "/weights: expected an array of 2 numbers"));
  EXPECT_THAT(error({{"choice", {1, 2}}, {"weights", {1, -1}}}),
              HasSubstr(where + "/weights/1: expected a finite number >= 0"));
  EXPECT_THAT(error({{"choice", {1, 2}}, {"weights", {0, 0}}}),
              HasSubstr(where + "/weights: expected weights with a positive"));
  // A bad node inside a choice value fails whichever value is drawn.
  EXPECT_THAT(error({{"choice", {1, {{"a/b~", {{"uniform", {2, 1}}}}}}}, {"weights", {1, 0}}}),
              HasSubstr(where + "/choice/1/a~1b~0/uniform: expected [a, b] with a <= b"));
}

TEST(SceneSamplingTest, RejectsDocumentsThatAreNotScenes) {
  EXPECT_THAT(ErrorOf([] { SampleConcreteScene(json::array(), 1, 0, "x.json"); }),
              HasSubstr("x.json:/: expected a scene object"));
  EXPECT_THAT(ErrorOf([] {
                SampleConcreteScene(json{{"seed", 1}}, 1, 0, "x.json");
              }),
              HasSubstr("x.json:/format"));
  EXPECT_THAT(ErrorOf([] {
                SampleConcreteScene(json{{"format", "legotracker.truth/1"}}, 1, 0, "x.json");
              }),
              HasSubstr("x.json:/format: expected \"legotracker.scene/<version>\""));
}

}  // namespace
}  // namespace lego
