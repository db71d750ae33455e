#pragma once

// Named tracker profiles: complete starting points for TrackerOptions, each
// shipped as an options file under scenes/profiles/ and compiled in.
//   "default": this project's options (the plain TrackerOptions defaults;
//              with a calibrated camera the ball thresholds are derived from
//              the view).
//   "paper":   the published method as the paper and its authors' code run
//              it (REFERENCE.md, last two sections): FMO-C with no level
//              floor and box centres as positions, the authors' online GBCV
//              with no maximum step and no pitch selection, no track
//              extension, no camera-aware thresholds, the plain IoU rule
//              with a 30 px ROI, a 1.5 Hz joint filter (the authors'
//              normalised 0.1 at 30 fps), a hard first-movement window, the
//              batter's gradient first step and the uncapped leg-lift
//              window, the bat's box corners.
// docs/cli.md, "The paper profile", lists every difference between the two.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace lego {

inline constexpr const char* kDefaultTrackerProfile = "default";

// The profile names, in a fixed order ("default", "paper").
std::vector<std::string> TrackerProfileNames();

// The profile's options document (legotracker.tracker_options/1). Throws
// InputError naming `where` and the known names for an unknown name.
// TrackerProfileOptions (tracker_options.h) turns it into options.
nlohmann::json TrackerProfileDocument(const std::string& name, const std::string& where);

}  // namespace lego
