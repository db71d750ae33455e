#pragma once
// Column padding for the plain-text tables (FormatScoreTable,
// FormatScoreSummary) as printf's "%-14s" and "%6s" pad: the width counts
// bytes, so a name with multi-byte UTF-8 characters ("±", a non-ASCII block
// name) keeps the columns these tables always had. ({fmt}'s own width counts
// characters, so "{:<14}" is not the same for such strings.)

#include <cstddef>
#include <string>

namespace lego {

// `s` followed by spaces up to `width` bytes (printf "%-<width>s").
inline std::string PadRight(const std::string& s, size_t width) {
  return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
}

// Spaces up to `width` bytes followed by `s` (printf "%<width>s").
inline std::string PadLeft(const std::string& s, size_t width) {
  return s.size() >= width ? s : std::string(width - s.size(), ' ') + s;
}

}  // namespace lego
