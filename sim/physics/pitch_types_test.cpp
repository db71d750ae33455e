#include "sim/physics/pitch_types.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "sim/scene/play.h"
#include "sim/scene/play_statistics.h"
#include "sim/scene/scene.h"
#include "tests/support/scene_json.h"
#include "tracker/core/input_error.h"

namespace lego {
namespace {

// Statcast means of shared/REFERENCE.md ("Pitch types"): speed (mph), and the
// magnitudes of induced vertical break and horizontal break (in) where it
// gives them (its signs mix conventions; IVB's sign is physical).
struct Reference {
  double mph, ivb_in, hb_in;
};
const std::map<std::string, Reference> kReference = {
    {"FF", {94.2, 15.7, 3.2}}, {"SI", {93.3, 7.8, 6.9}},  {"FC", {89.2, 7.7, 1.5}},
    {"SL", {85.1, 1.6, 3.1}},  {"CU", {79.3, -9.4, 3.8}}, {"CH", {85.5, 5.7, 4.8}}};

// A ball-only scene whose speed, spin and axis are drawn from the type's table.
Scene DrawnPitch(const std::string& type, int seed) {
  nlohmann::json doc = {{"format", "legotracker.scene/1"},
                        {"seed", seed},
                        {"duration_s", 1.0},
                        {"pitch",
                         {{"type", type},
                          {"release_time_s", 0.1},
                          {"release_m", {-0.5, 16.6, 1.8}},
                          {"plate_target_m", {0.0, 0.75}}}},
                        {"blocks", nlohmann::json::array({lego::test::SmallHomeBlockJson()})}};
  return ParseScene(doc, "pitch.json");
}

TEST(PitchTypes, DrawnPopulationsMatchTheStatcastMeansOfReference) {
  constexpr int kPitches = 40;
  for (const auto& [type, ref] : kReference) {
    double mph = 0, ivb = 0, hb = 0;
    for (int seed = 1; seed <= kPitches; ++seed) {
      const Scene scene = DrawnPitch(type, seed);
      const PlaySummary s = SummarisePlay(scene, Play(scene));
      mph += s.release_speed_mph / kPitches;
      ivb += s.induced_vertical_break_in / kPitches;
      hb += std::abs(s.horizontal_break_in) / kPitches;
    }
    // Speed sd ≈ 2.5 mph: the mean of 40 is within 1.5 mph (4 standard errors).
    EXPECT_NEAR(mph, ref.mph, 1.5) << type;
    // Break: within 2 in (the movement spreads are 1-3 in per pitch).
    EXPECT_NEAR(ivb, ref.ivb_in, 2.0) << type;
    EXPECT_NEAR(hb, ref.hb_in, 2.0) << type;
  }
}

TEST(PitchTypes, TheTenClassesOfThePaperAndAnErrorForOthers) {
  const char* codes[] = {"FF", "FT", "FC", "FS", "SI", "CU", "SL", "KC", "KN", "CH"};
  ASSERT_EQ(PitchTypeTable().size(), 10u);
  for (const char* c : codes) EXPECT_EQ(PitchTypeByCode(c, "x").code, c);
  try {
    PitchTypeByCode("XX", "scene.json:/pitch/type");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scene.json:/pitch/type"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("KN"), std::string::npos);
  }
}

}  // namespace
}  // namespace lego
