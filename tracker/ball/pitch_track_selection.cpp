#include "tracker/ball/pitch_track_selection.h"

#include <cmath>

#include "tracker/core/input_error.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

bool InCorridor(const BallTrack2d& track, const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                double fps, const PitchSelectionOptions& o) {
  if (track.points.size() < 2) return false;
  const Eigen::Vector2d axis = to - from;
  const double length = axis.norm();
  if (length < 1.0) return false;  // corridor degenerate in this view
  const Eigen::Vector2d u = axis / length;
  const Eigen::Vector2d travel = track.points.back().pixel - track.points.front().pixel;
  if (travel.norm() < 1e-9) return false;
  const double cos_angle = travel.normalized().dot(u);
  if (cos_angle < std::cos(o.max_direction_deviation_deg * kPi / 180.0)) return false;
  const int frames = track.points.back().frame - track.points.front().frame;
  if (fps > 0 && frames > 0) {
    const double seconds_per_corridor = (length / travel.dot(u)) * frames / fps;
    if (seconds_per_corridor > o.max_corridor_seconds) return false;
  }
  const double first_along = (track.points.front().pixel - from).dot(u) / length;
  if (first_along > o.max_first_along) return false;
  int inside = 0;
  for (const BallObservation& p : track.points) {
    const Eigen::Vector2d d = p.pixel - from;
    const double along = d.dot(u) / length;
    const double offset = std::abs(d.x() * u.y() - d.y() * u.x()) / length;
    if (along >= -o.along_margin && along <= 1 + o.along_margin &&
        offset <= o.max_offset_fraction) {
      ++inside;
    }
  }
  return inside >= o.min_inside_share * static_cast<double>(track.points.size());
}

}  // namespace

void PitchSelectionOptions::Check() const {
  if (!(max_direction_deviation_deg > 0 && max_direction_deviation_deg <= 180)) {
    throw InputError("pitch_selection.max_direction_deviation_deg", "expected a value in (0, 180]");
  }
  if (!(max_offset_fraction > 0 && max_offset_fraction <= 1)) {
    throw InputError("pitch_selection.max_offset_fraction", "expected a value in (0, 1]");
  }
  if (!(along_margin >= 0 && std::isfinite(along_margin))) {
    throw InputError("pitch_selection.along_margin", "expected a finite value >= 0");
  }
  if (!(min_inside_share > 0 && min_inside_share <= 1)) {
    throw InputError("pitch_selection.min_inside_share", "expected a value in (0, 1]");
  }
  if (!(max_corridor_seconds > 0 && std::isfinite(max_corridor_seconds))) {
    throw InputError("pitch_selection.max_corridor_seconds", "expected a finite value > 0");
  }
  if (!(max_first_along >= 0 && std::isfinite(max_first_along))) {
    throw InputError("pitch_selection.max_first_along", "expected a finite value >= 0");
  }
  if (!(min_length_share_uncalibrated > 0 && min_length_share_uncalibrated <= 1)) {
    throw InputError("pitch_selection.min_length_share_uncalibrated", "expected a value in (0, 1]");
  }
  if (!release_point_m.allFinite() || !plate_point_m.allFinite()) {
    throw InputError("pitch_selection.release_point_m", "expected finite points");
  }
}

PitchTrackChoice SelectPitchTrack(const std::vector<BallTrack2d>& tracks, const Camera* camera,
                                  const PitchSelectionOptions& options) {
  options.Check();
  PitchTrackChoice choice;
  if (tracks.empty()) return choice;
  auto take = [&](int i, const char* method) {
    choice.index = i;
    choice.track = tracks[i];
    choice.method = method;
    return choice;
  };
  auto longer = [&](int a, int b) {  // a beats b: more points, then more confident
    if (tracks[a].points.size() != tracks[b].points.size()) {
      return tracks[a].points.size() > tracks[b].points.size();
    }
    return tracks[a].confidence > tracks[b].confidence;
  };
  auto bright = [&](int i) { return options.prefer_bright_tracks && tracks[i].MeanContrast() > 0; };
  // a beats b: brighter (when preferred), then longer.
  auto beats = [&](int a, int b) { return bright(a) != bright(b) ? bright(a) : longer(a, b); };
  // a beats b among the long uncalibrated tracks: brighter (when preferred),
  // then earlier, then longer.
  auto earlier = [&](int a, int b) {
    if (bright(a) != bright(b)) return bright(a);
    const int fa = tracks[a].points.front().frame, fb = tracks[b].points.front().frame;
    return fa != fb ? fa < fb : longer(a, b);
  };
  if (!options.enabled) return take(0, "first (selection off)");
  int longest = 0;
  for (int i = 1; i < static_cast<int>(tracks.size()); ++i) {
    if (longer(i, longest)) longest = i;
  }
  if (camera) {
    const auto from = camera->ProjectToPixel(options.release_point_m);
    const auto to = camera->ProjectToPixel(options.plate_point_m);
    int best = -1;
    if (from && to) {
      for (int i = 0; i < static_cast<int>(tracks.size()); ++i) {
        if (InCorridor(tracks[i], *from, *to, camera->fps, options) &&
            (best < 0 || beats(i, best))) {
          best = i;
        }
      }
    }
    return best >= 0 ? take(best, "corridor") : take(longest, "longest");
  }
  const double min_points =
      options.min_length_share_uncalibrated * static_cast<double>(tracks[longest].points.size());
  int earliest = -1;
  for (int i = 0; i < static_cast<int>(tracks.size()); ++i) {
    if (tracks[i].points.empty() || static_cast<double>(tracks[i].points.size()) < min_points) {
      continue;
    }
    if (earliest < 0 || earlier(i, earliest)) earliest = i;
  }
  return take(earliest >= 0 ? earliest : longest, "earliest_long");
}

}  // namespace lego
