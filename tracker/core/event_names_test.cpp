#include "tracker/core/event_names.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace lego {
namespace {

TEST(EventNames, NamesRoundTrip) {
  std::set<std::string> names;
  for (const Event event : kAllEvents) {
    const std::string name = EventName(event);
    EXPECT_FALSE(name.empty());
    names.insert(name);
    ASSERT_TRUE(EventFromName(name).has_value()) << name;
    EXPECT_EQ(*EventFromName(name), event) << name;
  }
  EXPECT_EQ(names.size(), kAllEvents.size());  // no two events share a name
}

TEST(EventNames, FileFormatNames) {
  EXPECT_STREQ(EventName(Event::kBallRelease), "ball_release");
  EXPECT_STREQ(EventName(Event::kPitcherFirstMovement), "pitcher_first_movement");
  EXPECT_STREQ(EventName(Event::kBatBallContact), "bat_ball_contact");
  EXPECT_STREQ(EventName(Event::kBallReleaseFromArm), "ball_release_from_arm");
}

TEST(EventNames, RejectsUnknownNames) {
  EXPECT_FALSE(EventFromName("").has_value());
  EXPECT_FALSE(EventFromName("release").has_value());
  EXPECT_FALSE(EventFromName("first_movement").has_value());
  EXPECT_FALSE(EventFromName("Ball_Release").has_value());
  EXPECT_FALSE(EventFromName("pitcher").has_value());
}

}  // namespace
}  // namespace lego
