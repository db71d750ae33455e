#include "eval/place/detection_error_model.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "eval/embedded_detection_error_model.h"
#include "eval/scoring/ball_scoring.h"
#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"

namespace lego {
namespace {

constexpr const char* kFormat = "legotracker.detection_error_model/1";

int BinOf(const std::vector<double>& edges, double v) {
  int bin = 0;
  for (size_t i = 1; i + 1 < edges.size(); ++i) {
    if (v >= edges[i]) bin = static_cast<int>(i);
  }
  return bin;
}

void CheckEdges(const std::vector<double>& edges, const std::string& name) {
  if (edges.size() < 2 || edges[0] != 0) {
    throw InputError(name, "expected at least two bin edges starting at 0");
  }
  for (size_t i = 1; i < edges.size(); ++i) {
    if (!(edges[i] > edges[i - 1]) || !std::isfinite(edges[i])) {
      throw InputError(fmt::format("{}/{}", name, i), "expected finite, increasing edges");
    }
  }
}

}  // namespace

void DetectionErrorModel::Check() const {
  CheckEdges(radius_edges_px, "radius_edges_px");
  CheckEdges(blur_edges_px, "blur_edges_px");
  if (min_samples < 1) throw InputError("min_samples", "expected at least 1");
  if (cells.size() != radius_edges_px.size() - 1) {
    throw InputError("cells", fmt::format("expected {} rows (one per radius bin), got {}",
                                          radius_edges_px.size() - 1, cells.size()));
  }
  bool any = false;
  for (size_t r = 0; r < cells.size(); ++r) {
    if (cells[r].size() != blur_edges_px.size() - 1) {
      throw InputError(fmt::format("cells/{}", r),
                       fmt::format("expected {} cells (one per blur bin), got {}",
                                   blur_edges_px.size() - 1, cells[r].size()));
    }
    for (size_t b = 0; b < cells[r].size(); ++b) {
      const Cell& c = cells[r][b];
      const std::string where = fmt::format("cells/{}/{}", r, b);
      if (c.frames < 0 || c.detections < 0 || c.detections > c.frames) {
        throw InputError(where, "expected 0 <= detections <= frames");
      }
      if (!(c.sigma_px >= 0) || !std::isfinite(c.sigma_px)) {
        throw InputError(where + "/sigma_px", "expected a finite value >= 0");
      }
      if (!(c.detect_share >= 0 && c.detect_share <= 1)) {
        throw InputError(where + "/detect_share", "expected a share in [0, 1]");
      }
      if (c.frames >= min_samples && c.detections > 0) any = true;
    }
  }
  if (!any) {
    throw InputError("cells", fmt::format("expected at least one cell with {} frames (min_samples) "
                                          "and a detection",
                                          min_samples));
  }
}

DetectionErrorModel::Expectation DetectionErrorModel::Lookup(double radius_px,
                                                             double blur_px) const {
  const int r0 = BinOf(radius_edges_px, radius_px);
  const int b0 = BinOf(blur_edges_px, blur_px);
  // The nearest cell (bin distance; ties to the smaller blur, then radius)
  // that passes `usable`.
  auto nearest = [&](const std::function<bool(const Cell&)>& usable) -> const Cell* {
    const Cell* best = nullptr;
    int best_distance = std::numeric_limits<int>::max();
    for (int b = 0; b < static_cast<int>(blur_edges_px.size()) - 1; ++b) {
      for (int r = 0; r < static_cast<int>(radius_edges_px.size()) - 1; ++r) {
        const Cell& c = cells[r][b];
        if (!usable(c)) continue;
        const int d = std::abs(r - r0) + std::abs(b - b0);
        if (d < best_distance) {
          best_distance = d;
          best = &c;
        }
      }
    }
    return best;
  };
  // The share from the nearest cell with enough frames (a cell where the
  // tracker never found the ball says 0); the sd from the nearest cell with
  // enough frames and detections.
  const Cell* share = nearest([&](const Cell& c) { return c.frames >= min_samples; });
  const Cell* sigma =
      nearest([&](const Cell& c) { return c.frames >= min_samples && c.detections > 0; });
  if (!share || !sigma) return {};
  return {sigma->sigma_px, share->detect_share};
}

nlohmann::json DetectionErrorModel::ToJson() const {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& row : cells) {
    nlohmann::json out = nlohmann::json::array();
    for (const Cell& c : row) {
      out.push_back({{"frames", c.frames},
                     {"detections", c.detections},
                     {"sigma_px", c.sigma_px},
                     {"detect_share", c.detect_share}});
    }
    rows.push_back(out);
  }
  return {{"format", kFormat},
          {"radius_edges_px", radius_edges_px},
          {"blur_edges_px", blur_edges_px},
          {"min_samples", min_samples},
          {"cells", rows},
          {"provenance", provenance}};
}

DetectionErrorModel DetectionErrorModel::FromJson(const nlohmann::json& doc,
                                                  const std::string& file) {
  const JsonView v(doc, file);
  v.RequireFormat(kFormat);
  v.RequireOnlyKeys(
      {"format", "radius_edges_px", "blur_edges_px", "min_samples", "cells", "provenance"});
  DetectionErrorModel m;
  m.radius_edges_px = v.DoubleArray("radius_edges_px");
  m.blur_edges_px = v.DoubleArray("blur_edges_px");
  m.min_samples = v.PositiveInt("min_samples");
  if (v.Has("provenance")) m.provenance = v.Object("provenance").value();
  const JsonView rows = v.Array("cells");
  m.cells.clear();
  for (size_t r = 0; r < rows.Size(); ++r) {
    const JsonView row = rows.Element(r);
    if (!row.value().is_array()) row.Fail("", "expected an array of cells");
    std::vector<Cell> out;
    for (size_t b = 0; b < row.Size(); ++b) {
      const JsonView c = row.Element(b);
      c.RequireOnlyKeys({"frames", "detections", "sigma_px", "detect_share"});
      Cell cell;
      cell.frames = c.Int("frames");
      cell.detections = c.Int("detections");
      cell.sigma_px = c.NonNegativeDouble("sigma_px");
      cell.detect_share = c.NonNegativeDouble("detect_share");
      out.push_back(cell);
    }
    m.cells.push_back(out);
  }
  try {
    m.Check();
  } catch (const InputError& e) {
    throw InputError(v.Where(), e.what());
  }
  return m;
}

std::vector<DetectionSample> DetectionSamplesOfBlock(const BlockTruth& truth,
                                                     const BallTrack2d& track,
                                                     double max_distance_px,
                                                     double min_visible_share) {
  std::vector<const BallObservation*> by_frame(truth.frames.size(), nullptr);
  for (const BallObservation& o : track.points) {
    if (o.frame >= 0 && o.frame < static_cast<int>(by_frame.size()) && !by_frame[o.frame]) {
      by_frame[o.frame] = &o;
    }
  }
  std::vector<DetectionSample> out;
  for (size_t i = 0; i < truth.frames.size(); ++i) {
    const BallFrameTruth& f = truth.frames[i].ball;
    if (!(f.in_flight && f.in_image && f.visible_share >= min_visible_share)) continue;
    DetectionSample s;
    s.radius_px = f.radius_px;
    s.blur_px = (f.streak_end_px - f.streak_start_px).norm();
    const BallObservation* o = by_frame[i];
    if (o && DistanceToSegment(o->pixel, f.streak_start_px, f.streak_end_px) <= max_distance_px) {
      s.detected = true;
      s.error_px = o->pixel - f.pixel;
    }
    out.push_back(s);
  }
  return out;
}

DetectionErrorModel FitDetectionErrorModel(const std::vector<DetectionSample>& samples,
                                           DetectionErrorModel bins) {
  CheckEdges(bins.radius_edges_px, "radius_edges_px");
  CheckEdges(bins.blur_edges_px, "blur_edges_px");
  const size_t nr = bins.radius_edges_px.size() - 1;
  const size_t nb = bins.blur_edges_px.size() - 1;
  bins.cells.assign(nr, std::vector<DetectionErrorModel::Cell>(nb));
  std::vector<std::vector<double>> sum_sq(nr, std::vector<double>(nb, 0.0));
  for (const DetectionSample& s : samples) {
    const int r = BinOf(bins.radius_edges_px, s.radius_px);
    const int b = BinOf(bins.blur_edges_px, s.blur_px);
    DetectionErrorModel::Cell& c = bins.cells[r][b];
    ++c.frames;
    if (s.detected) {
      ++c.detections;
      sum_sq[r][b] += s.error_px.squaredNorm();
    }
  }
  for (size_t r = 0; r < nr; ++r) {
    for (size_t b = 0; b < nb; ++b) {
      DetectionErrorModel::Cell& c = bins.cells[r][b];
      c.detect_share = c.frames > 0 ? static_cast<double>(c.detections) / c.frames : 0.0;
      c.sigma_px = c.detections > 0 ? std::sqrt(sum_sq[r][b] / c.detections / 2.0) : 0.0;
    }
  }
  return bins;
}

const DetectionErrorModel& DefaultDetectionErrorModel() {
  static const DetectionErrorModel model =
      DetectionErrorModel::FromJson(nlohmann::json::parse(kEmbeddedDetectionErrorModel),
                                    "scenes/place/detection_error_model.json (compiled in)");
  return model;
}

}  // namespace lego
