#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "eval/place/placement_spec.h"

namespace lego {

// One value per candidate (NaN: none, drawn grey), drawn as a top-down map of
// the ground plan: each mount cell coloured by the best (lowest when
// lower_is_better, else highest) value over the candidates at that (x, y)
// (several heights, camera models), the field (home plate, the bases, the
// mound, the foul lines) on it, the `marked` candidates circled and numbered,
// a colour bar with the values at its ends, and the title. A logarithmic
// scale when the values span more than a factor of 20.
struct PlacementMap {
  std::string title;
  std::string unit;
  std::vector<double> values;
  bool lower_is_better = true;
  std::vector<int> marked;
};

// BGR image, `width_px` wide. Throws InputError when values and candidates differ in size.
cv::Mat DrawPlacementMap(const std::vector<PlacementCandidate>& candidates, const PlacementMap& map,
                         int width_px = 900);

}  // namespace lego
