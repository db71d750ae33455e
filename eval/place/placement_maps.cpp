#include "eval/place/placement_maps.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <opencv2/imgproc.hpp>

#include "sim/scene/mound_geometry.h"
#include "tracker/core/input_error.h"

namespace lego {
namespace {

constexpr double kBaseDistanceM = 27.432;  // 90 ft
constexpr int kMarginPx = 40;
constexpr int kBarPx = 70;

}  // namespace

cv::Mat DrawPlacementMap(const std::vector<PlacementCandidate>& candidates, const PlacementMap& map,
                         int width_px) {
  if (map.values.size() != candidates.size()) {
    throw InputError("PlacementMap.values",
                     fmt::format("expected one value per candidate ({}), got {}", candidates.size(),
                                 map.values.size()));
  }
  // The plan: every mount and the infield.
  double x0 = -kBaseDistanceM, x1 = kBaseDistanceM, y0 = -3, y1 = kBaseDistanceM * std::sqrt(2.0);
  for (const PlacementCandidate& c : candidates) {
    x0 = std::min(x0, c.position_m.x());
    x1 = std::max(x1, c.position_m.x());
    y0 = std::min(y0, c.position_m.y());
    y1 = std::max(y1, c.position_m.y());
  }
  x0 -= 5;
  x1 += 5;
  y0 -= 5;
  y1 += 5;
  const double scale = (width_px - 2 * kMarginPx) / (x1 - x0);
  const int height_px = static_cast<int>((y1 - y0) * scale) + 2 * kMarginPx + kBarPx;
  cv::Mat img(height_px, width_px, CV_8UC3, cv::Scalar(40, 40, 40));
  // North up = toward centre field: +y up in the image, +x right.
  auto to_px = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround(kMarginPx + (x - x0) * scale)),
                     static_cast<int>(std::lround(kMarginPx + (y1 - y) * scale)));
  };

  // Best value per (x, y) cell.
  std::map<std::pair<long, long>, std::pair<double, const PlacementCandidate*>> cells;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (size_t i = 0; i < candidates.size(); ++i) {
    const double v = map.values[i];
    const auto key = std::make_pair(std::lround(candidates[i].position_m.x() * 100),
                                    std::lround(candidates[i].position_m.y() * 100));
    auto it = cells.find(key);
    if (it == cells.end()) {
      cells[key] = {v, &candidates[i]};
    } else if (std::isfinite(v) &&
               (!std::isfinite(it->second.first) ||
                (map.lower_is_better ? v < it->second.first : v > it->second.first))) {
      it->second.first = v;
    }
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  const bool log_scale = lo > 0 && hi / lo > 20;
  auto unit_of = [&](double v) {
    if (!(hi > lo)) return 0.5;
    const double u = log_scale ? (std::log(v) - std::log(lo)) / (std::log(hi) - std::log(lo))
                               : (v - lo) / (hi - lo);
    return map.lower_is_better ? 1 - u : u;  // 1 = best = bright
  };
  cv::Mat ramp(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i) ramp.at<uint8_t>(0, i) = static_cast<uint8_t>(i);
  cv::Mat colours;
  cv::applyColorMap(ramp, colours, cv::COLORMAP_VIRIDIS);
  auto colour = [&](double u) {
    const cv::Vec3b c = colours.at<cv::Vec3b>(0, std::clamp(static_cast<int>(u * 255), 0, 255));
    return cv::Scalar(c[0], c[1], c[2]);
  };
  // Cell size: the nearest distance between two cells (a grid's step).
  double step = 3;
  {
    double nearest = std::numeric_limits<double>::infinity();
    std::vector<Eigen::Vector2d> xy;
    for (const auto& [key, cell] : cells) xy.emplace_back(cell.second->position_m.head<2>());
    for (size_t a = 0; a < xy.size() && a < 400; ++a) {
      for (size_t b = a + 1; b < xy.size(); ++b)
        nearest = std::min(nearest, (xy[a] - xy[b]).norm());
    }
    if (std::isfinite(nearest) && nearest > 0.5) step = std::min(nearest, 10.0);
  }
  const int half = std::max(2, static_cast<int>(0.5 * step * scale) - 1);
  for (const auto& [key, cell] : cells) {
    const cv::Point c = to_px(cell.second->position_m.x(), cell.second->position_m.y());
    const cv::Scalar fill =
        std::isfinite(cell.first) ? colour(unit_of(cell.first)) : cv::Scalar(90, 90, 90);
    cv::rectangle(img, c - cv::Point(half, half), c + cv::Point(half, half), fill, cv::FILLED);
  }

  // The field: foul lines, the diamond, the mound, home plate.
  const cv::Scalar white(235, 235, 235);
  const double line = std::max(x1, -x0) * 1.2;
  cv::line(img, to_px(0, 0), to_px(line, line), white, 1, cv::LINE_AA);
  cv::line(img, to_px(0, 0), to_px(-line, line), white, 1, cv::LINE_AA);
  const double b = kBaseDistanceM / std::sqrt(2.0);
  cv::line(img, to_px(b, b), to_px(0, 2 * b), white, 1, cv::LINE_AA);
  cv::line(img, to_px(-b, b), to_px(0, 2 * b), white, 1, cv::LINE_AA);
  cv::circle(img, to_px(0, MoundGeometry::kCentreYM), std::max(2, static_cast<int>(2.74 * scale)),
             white, 1, cv::LINE_AA);
  cv::circle(img, to_px(0, 0), 3, white, cv::FILLED, cv::LINE_AA);

  for (size_t m = 0; m < map.marked.size(); ++m) {
    const PlacementCandidate& c = candidates.at(map.marked[m]);
    const cv::Point p = to_px(c.position_m.x(), c.position_m.y());
    cv::circle(img, p, half + 6, cv::Scalar(0, 0, 255), 2, cv::LINE_AA);
    cv::putText(img, std::to_string(m + 1), p + cv::Point(half + 8, -half - 4),
                cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 255), 2, cv::LINE_AA);
  }

  // Title and colour bar (best at the right).
  cv::putText(img, map.title, cv::Point(kMarginPx, 26), cv::FONT_HERSHEY_SIMPLEX, 0.6, white, 1,
              cv::LINE_AA);
  const int bar_y = height_px - kBarPx + 20, bar_x0 = kMarginPx, bar_x1 = width_px - kMarginPx;
  for (int x = bar_x0; x < bar_x1; ++x) {
    const double u = static_cast<double>(x - bar_x0) / (bar_x1 - bar_x0);
    cv::line(img, cv::Point(x, bar_y), cv::Point(x, bar_y + 14), colour(u));
  }
  if (std::isfinite(lo)) {
    const double worst = map.lower_is_better ? hi : lo, best = map.lower_is_better ? lo : hi;
    cv::putText(img, fmt::format("{:.3g} {}", worst, map.unit), cv::Point(bar_x0, bar_y + 34),
                cv::FONT_HERSHEY_SIMPLEX, 0.5, white, 1, cv::LINE_AA);
    const std::string right = fmt::format("{:.3g} {}{}", best, map.unit, log_scale ? " (log)" : "");
    cv::putText(img, right, cv::Point(bar_x1 - 9 * static_cast<int>(right.size()), bar_y + 34),
                cv::FONT_HERSHEY_SIMPLEX, 0.5, white, 1, cv::LINE_AA);
  }
  return img;
}

}  // namespace lego
