#include "tracker/core/roles.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace lego {
namespace {

TEST(Roles, NamesRoundTrip) {
  std::set<std::string> names;
  for (const Role role : kAllRoles) {
    const std::string name = RoleName(role);
    EXPECT_FALSE(name.empty());
    names.insert(name);
    ASSERT_TRUE(RoleFromName(name).has_value()) << name;
    EXPECT_EQ(*RoleFromName(name), role) << name;
  }
  EXPECT_EQ(names.size(), kAllRoles.size());  // no two roles share a name
}

TEST(Roles, FileFormatNames) {
  EXPECT_STREQ(RoleName(Role::kPitcher), "pitcher");
  EXPECT_STREQ(RoleName(Role::kBatter), "batter");
  EXPECT_STREQ(RoleName(Role::kCatcher), "catcher");
  EXPECT_STREQ(RoleName(Role::kUmpire), "umpire");
}

TEST(Roles, RejectsUnknownNames) {
  EXPECT_FALSE(RoleFromName("").has_value());
  EXPECT_FALSE(RoleFromName("Pitcher").has_value());
  EXPECT_FALSE(RoleFromName("pitcher ").has_value());
  EXPECT_FALSE(RoleFromName("shortstop").has_value());
  EXPECT_FALSE(RoleFromName("ball_release").has_value());
}

}  // namespace
}  // namespace lego
