#include "eval/ablate/ablation_plan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tracker/core/input_error.h"

namespace lego {
namespace {

using nlohmann::json;

std::string ErrorOf(const json& doc) {
  try {
    AblationPlanFromJson(doc, "plan.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(AblationPlan, ShippedPlanHasThePaperTheDefaultAndOneVariantPerDeviation) {
  const AblationPlan plan = DefaultAblationPlan();
  ASSERT_GE(plan.variants.size(), 3u);
  EXPECT_EQ(plan.variants[0].name, "paper");
  EXPECT_EQ(plan.variants[0].profile, "paper");
  EXPECT_EQ(plan.variants[1].name, "default");
  for (size_t i = 2; i < plan.variants.size(); ++i) {
    const AblationVariant& v = plan.variants[i];
    EXPECT_EQ(v.profile, "default") << v.name;
    EXPECT_FALSE(v.options.empty()) << v.name;  // a deviation turned back
    EXPECT_FALSE(v.paper.empty()) << v.name;
    EXPECT_FALSE(v.ours.empty()) << v.name;
  }
}

TEST(AblationPlan, BadPlansNameTheFileAndPath) {
  const json ok = {{"format", "legotracker.ablation/1"},
                   {"variants", {{{"name", "a"}, {"options", {{"gbcv", {{"min_dist_px", 5}}}}}}}}};
  EXPECT_EQ(ErrorOf(ok), "");
  json dup = ok;
  dup["variants"].push_back({{"name", "a"}});
  EXPECT_NE(ErrorOf(dup).find("plan.json:/variants/1/name"), std::string::npos) << ErrorOf(dup);
  json profile = ok;
  profile["variants"][0]["profile"] = "papr";
  EXPECT_NE(ErrorOf(profile).find("unknown tracker profile"), std::string::npos);
  json option = ok;
  option["variants"][0]["options"] = {{"gbcv", {{"min_dist", 5}}}};
  EXPECT_NE(ErrorOf(option).find("plan.json:/variants/0/options"), std::string::npos)
      << ErrorOf(option);
  json key = ok;
  key["variants"][0]["opts"] = json::object();
  EXPECT_NE(ErrorOf(key).find("opts"), std::string::npos);
  EXPECT_NE(ErrorOf({{"format", "legotracker.ablation/1"}, {"variants", json::array()}}), "");
  EXPECT_NE(ErrorOf({{"format", "legotracker.scene/1"}, {"variants", ok["variants"]}}), "");
}

TEST(AblationPlan, TablesHaveOneRowPerVariantAndDashForUnmeasured) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<AblationResult> results = {
      {"paper",
       {{"ball_f1", "cam", 0.5}, {"multi_release_speed_error_mph_mean_abs", "multi_block", 2.25}}},
      {"default", {{"ball_f1", "cam", 0.875}, {"batter_leg_lift_within_share", "cam", nan}}}};
  const std::string t = FormatAblationTables(results);
  EXPECT_NE(t.find("block cam"), std::string::npos);
  EXPECT_NE(t.find("| paper | – | – | 0.500 |"), std::string::npos) << t;
  EXPECT_NE(t.find("| default | – | – | 0.875 |"), std::string::npos) << t;
  EXPECT_NE(t.find("| 2.250 |\n"), std::string::npos) << t;  // the 3D error, last column
  const json j = AblationResultsToJson(results);
  EXPECT_DOUBLE_EQ(j["variants"][1]["blocks"]["cam"]["ball_f1"], 0.875);
  EXPECT_TRUE(j["variants"][1]["blocks"]["cam"]["batter_leg_lift_within_share"].is_null());
  EXPECT_DOUBLE_EQ(j["variants"][0]["multi_release_speed_error_mph_mean_abs"], 2.25);
}

}  // namespace
}  // namespace lego
