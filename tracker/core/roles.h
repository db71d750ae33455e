#pragma once

#include <array>
#include <optional>
#include <string_view>

namespace lego {

// The people on the field. Their names are the file formats' role strings
// (scene.json sections, truth.json "role", detections and track.json keys).
enum class Role { kPitcher, kBatter, kCatcher, kUmpire };

inline constexpr std::array<Role, 4> kAllRoles = {Role::kPitcher, Role::kBatter, Role::kCatcher,
                                                  Role::kUmpire};

// The one name table of the roles.
inline const char* RoleName(Role role) {
  switch (role) {
    case Role::kPitcher:
      return "pitcher";
    case Role::kBatter:
      return "batter";
    case Role::kCatcher:
      return "catcher";
    case Role::kUmpire:
      return "umpire";
  }
  return "";
}

// The role named `name`; nullopt for any other string.
inline std::optional<Role> RoleFromName(std::string_view name) {
  for (const Role role : kAllRoles) {
    if (name == RoleName(role)) return role;
  }
  return std::nullopt;
}

}  // namespace lego
