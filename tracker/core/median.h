#pragma once

// The median of a sample, as the event detectors take it.

#include <algorithm>
#include <vector>

namespace lego {

// The median of v (non-empty): its middle value, or the mean of the two
// middle values for an even count. Reorders v; O(n).
inline double MedianInPlace(std::vector<double>& v) {
  const size_t h = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + h, v.end());
  const double upper = v[h];
  if (v.size() % 2 == 1) return upper;
  return 0.5 * (*std::max_element(v.begin(), v.begin() + h) + upper);
}

}  // namespace lego
