#pragma once

// Where one block's tracker options come from. The layers, lowest first:
//   1. the plain defaults (`base`), or the profile's options (`profile`);
//   2. for a calibrated block, the camera-aware ball thresholds derived from
//      its view (tracker/pipeline/view_defaults.h), replacing base's values of
//      fmoc.k, jitter_frames, min_area_px, min_level and gbcv.min_dist_px,
//      max_dist_px;
//   3. every overlay in order (a scene's tracker_options, an --options file,
//      a tuning trial): a key given there always wins over a derived value.
// The view_defaults section that steers layer 2 is itself read from the
// overlays, so a file can tune or switch off the derivation.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tracker/core/camera.h"
#include "tracker/pipeline/tracker_options.h"
#include "tracker/pipeline/view_defaults.h"

namespace lego {

struct TrackerOptionsOverlay {
  nlohmann::json doc;  // legotracker.tracker_options/1, any subset of keys
  std::string where;   // file (and JSON path) the errors name
};

struct TrackerOptionsSource {
  TrackerOptions base;
  // A profile chosen on the command line (--tracker-profile): base becomes
  // that profile's options, and a "profile" key in an overlay that names
  // another one is ignored (a warning says so), so the flag wins over a
  // scene's or a file's choice while their other keys still apply over it.
  std::optional<std::string> profile;
  std::vector<TrackerOptionsOverlay> overlays;
  // False: layer 2 is skipped for every block (options used exactly as
  // given, e.g. by tests and benchmarks that fix every threshold).
  bool derive_from_view = true;

  // Options used exactly as given, for every block.
  static TrackerOptionsSource Fixed(const TrackerOptions& options);
  // Adds an overlay; empty documents are skipped.
  TrackerOptionsSource& Overlay(nlohmann::json doc, std::string where);

  // The options of a block seen by `camera` (nullptr: uncalibrated, layers 1
  // and 3 only). `derived`, when given, receives the thresholds of layer 2
  // (nullopt when it did not apply). Throws InputError naming the overlay
  // and JSON path of a bad key or value.
  TrackerOptions Resolve(const Camera* camera,
                         std::optional<ViewBallThresholds>* derived = nullptr) const;
};

// The derived thresholds and the ball image they came from, as track.json
// shows them per block ("view_defaults").
nlohmann::json ViewBallThresholdsToJson(const ViewBallThresholds& derived);

}  // namespace lego
