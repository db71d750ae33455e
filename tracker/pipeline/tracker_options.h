#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "tracker/ball/fmoc.h"
#include "tracker/ball/gbcv.h"
#include "tracker/ball/pitch_track_selection.h"
#include "tracker/ball/plane_speed.h"
#include "tracker/ball/track_extension.h"
#include "tracker/fit3d/nathan_fit.h"
#include "tracker/fit3d/pitchfx_fit.h"
#include "tracker/pipeline/play_tracking.h"
#include "tracker/pipeline/view_defaults.h"

namespace lego {

// Turning one block's ball track into a release time when no pose is
// available: the first track points, placed on the vertical plane, are
// extrapolated back to the release distance fit.release_y_m (the same one the
// multi-block fit uses; Statcast's extension of 6-6.5 ft puts it near 54 ft).
struct ReleaseOptions {
  // Track points (from the first) used for the extrapolation; more points
  // average noise, fewer keep it local (the ball decelerates ~4 m/s^2).
  int fit_points = 12;
  void Check() const;
};

// Every setting of the tracker; one JSON file holds them all, so a tuned
// setting is a file ("legotracker.tracker_options/1"; every key optional).
struct TrackerOptions {
  // The profile these options start from (tracker/pipeline/tracker_profiles.h):
  // "default" or "paper". A document's "profile" key naming another profile
  // resets every option to that profile before its other keys apply.
  std::string profile = "default";
  FmocOptions fmoc;
  GbcvOptions gbcv;
  PitchSelectionOptions pitch_selection;
  TrackExtensionOptions extension;
  PlaneSpeedOptions plane;
  PitchFxFitOptions fit;
  // The physical (Nathan) fit after the nine-parameter one: spin.
  NathanFitOptions physical_fit;
  ReleaseOptions release;
  // Players, events and bat (used when a block has pose input).
  PlayTrackingOptions players;
  // How a calibrated block's ball thresholds are derived from its view
  // (TrackerOptionsSource::Resolve applies them).
  ViewDefaultsOptions view_defaults;
  void Check() const;
  // Check() and the constraints that depend on a block's frame rate (the
  // joint filter's cutoff below Nyquist); the error names the block. `run`
  // and `track` call it for every block before any long work.
  void CheckForBlock(const std::string& block, double fps) const;
};

nlohmann::json TrackerOptionsToJson(const TrackerOptions& options);
// Reads any subset of the keys over the defaults. A "profile" key naming a
// profile other than defaults.profile starts from that profile instead (so
// {"profile": "paper", "gbcv": {...}} is the paper's method with one change).
// An unknown key or profile, a wrong type or a broken constraint throws
// InputError naming `file` and the JSON path.
TrackerOptions TrackerOptionsFromJson(const nlohmann::json& doc, const std::string& file,
                                      TrackerOptions defaults = {});
TrackerOptions ReadTrackerOptionsFile(const std::string& path, TrackerOptions defaults = {});

// TrackerOptions{} with the profile's document (tracker_profiles.h) over it,
// `profile` set to the name. Throws InputError naming `where` and the known
// profiles for an unknown name.
TrackerOptions TrackerProfileOptions(const std::string& name, const std::string& where);

}  // namespace lego
