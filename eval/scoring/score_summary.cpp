#include "eval/scoring/score_summary.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "eval/scoring/text_columns.h"
#include "tracker/core/input_error.h"

namespace lego {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Events of a block: name, where the error sits in a block or its players
// object (for score files without "events"), and whether it lives in players.
struct EventKey {
  const char* name;
  const char* legacy_error_key;
  bool in_players;
};
constexpr EventKey kEventKeys[] = {
    {"release_frame", "release_frame_error", false},
    {"single_camera_release_frame", "single_camera_release_frame_error", false},
    {"release_from_arm", "release_from_arm_error_frames", true},
    {"first_movement", "first_movement_error_frames", true},
    {"first_movement_world", "first_movement_world_error_frames", true},
    {"first_movement_run", "first_movement_run_error_frames", true},
    {"batter_leg_lift", "batter_leg_lift_error_frames", true},
    {"batter_foot_down", "batter_foot_down_error_frames", true},
    {"batter_first_step", "batter_first_step_error_frames", true},
};

// Running sums of one value.
struct ValueSums {
  int n = 0;
  double sum = 0, abs_sum = 0, sq_sum = 0;
  void Add(double v) {
    ++n;
    sum += v;
    abs_sum += std::abs(v);
    sq_sum += v * v;
  }
  ValueSummary Summary(const std::string& name) const {
    ValueSummary s;
    s.name = name;
    s.plays = n;
    s.mean = n ? sum / n : kNaN;
    s.mean_abs = n ? abs_sum / n : kNaN;
    s.rms = n ? std::sqrt(sq_sum / n) : kNaN;
    return s;
  }
};

struct EventSums {
  EventSummary s;
  ValueSums errors;
};

// Within the event's tolerance: frames, or seconds at the block's fps.
bool WithinTolerance(const EventSummary& s, int error, double fps) {
  if (s.tolerance_s > 0) return EventTolerance{0, s.tolerance_s}.Within(error, fps);
  return std::abs(error) <= s.tolerance_frames;
}

struct BlockSums {
  std::string name;
  int plays = 0, plays_with_players = 0;
  std::vector<EventSums> events;
  std::map<std::string, CountSummary> counts;
  std::vector<std::string> count_order;
  std::map<std::string, ValueSums> values;
  std::vector<std::string> value_order;

  void Count(const std::string& name, long count, long total) {
    auto [it, inserted] = counts.emplace(name, CountSummary{name, 0, 0, 0});
    if (inserted) count_order.push_back(name);
    it->second.count += count;
    it->second.total += total;
    ++it->second.plays;
  }
  void Value(const std::string& name, double v) {
    auto [it, inserted] = values.emplace(name, ValueSums{});
    if (inserted) value_order.push_back(name);
    it->second.Add(v);
  }
};

// Typed access with errors naming the source and the JSON path.
class Reader {
 public:
  explicit Reader(const std::string& source) : source_(source) {}
  const nlohmann::json& Object(const nlohmann::json& parent, const std::string& key,
                               const std::string& path) const {
    const auto it = parent.find(key);
    if (it == parent.end() || !it->is_object()) Refuse(path + "/" + key, "an object");
    return *it;
  }
  // nullopt for an absent key or null.
  std::optional<double> Number(const nlohmann::json& parent, const std::string& key,
                               const std::string& path) const {
    const auto it = parent.find(key);
    if (it == parent.end() || it->is_null()) return std::nullopt;
    if (!it->is_number()) Refuse(path + "/" + key, "a number or null");
    return it->get<double>();
  }
  double RequiredNumber(const nlohmann::json& parent, const std::string& key,
                        const std::string& path) const {
    const std::optional<double> v = Number(parent, key, path);
    if (!v) Refuse(path + "/" + key, "a number");
    return *v;
  }
  // A count of frames or detections: a number in [0, 1e12] (so sums over
  // plays cannot overflow), rounded.
  long RequiredCount(const nlohmann::json& parent, const std::string& key,
                     const std::string& path) const {
    const double v = RequiredNumber(parent, key, path);
    if (!(v >= 0 && v <= 1e12)) Refuse(path + "/" + key, "a count in [0, 1e12]");
    return std::lround(v);
  }
  // A frame number or frame error, rounded; nullopt for an absent key or
  // null. Bounded so that differences of two fit an int.
  std::optional<int> Frame(const nlohmann::json& parent, const std::string& key,
                           const std::string& path) const {
    const std::optional<double> v = Number(parent, key, path);
    if (!v) return std::nullopt;
    if (!(std::abs(*v) <= 1e9)) Refuse(path + "/" + key, "a frame number in [-1e9, 1e9] or null");
    return static_cast<int>(std::lround(*v));
  }
  // Throws InputError("<source>: <path>", "expected <expected>").
  [[noreturn]] void Refuse(const std::string& path, const std::string& expected) const {
    throw InputError(source_ + ": " + path, "expected " + expected);
  }

 private:
  std::string source_;
};

void AddEvent(EventSums& e, double fps, std::optional<int> estimate, std::optional<int> truth,
              bool scorable = true) {
  if (!scorable) {
    ++e.s.not_scorable;
  } else if (truth) {
    ++e.s.plays_with_truth;
    if (estimate) {
      ++e.s.estimated;
      const int error = *estimate - *truth;
      e.errors.Add(error);
      if (WithinTolerance(e.s, error, fps)) ++e.s.within;
    }
  } else if (estimate) {
    ++e.s.false_estimates;
  }
}

// The ball detector's counts of one block.
void AddBallSums(const Reader& r, const nlohmann::json& b, const std::string& path,
                 BlockSums& sums) {
  const nlohmann::json& ball = r.Object(b, "ball", path);
  sums.Count("ball_true_positives_per_positive",
             r.RequiredCount(ball, "true_positives", path + "/ball"),
             r.RequiredCount(ball, "positives", path + "/ball"));
  sums.Count("ball_true_positives_per_detection",
             r.RequiredCount(ball, "true_positives", path + "/ball"),
             r.RequiredCount(ball, "detections", path + "/ball"));
  if (const auto v = r.Number(b, "plane_release_speed_error_mph", path)) {
    sums.Value("plane_release_speed_error_mph", *v);
  }
}

// Each event of one block: from the block (the release frame, legacy error
// keys) or from its players' events. `players` and `events` may be null.
void AddEventSums(const Reader& r, const nlohmann::json& b, const std::string& path,
                  const nlohmann::json* players, const nlohmann::json* events, BlockSums& sums) {
  const std::optional<double> block_fps = r.Number(b, "fps", path);
  const double fps = block_fps ? *block_fps : 0;
  for (const EventSums& e : sums.events) {
    if (e.s.tolerance_s > 0 && !(fps > 0 && std::isfinite(fps))) {
      r.Refuse(path + "/fps",
               fmt::format("the block's frame rate (> 0) for the tolerance of {} in seconds; "
                           "score files written before it was stored have none: score again",
                           e.s.name));
    }
  }
  for (EventSums& e : sums.events) {
    const EventKey* key = nullptr;
    for (const EventKey& k : kEventKeys) {
      if (e.s.name == k.name) key = &k;
    }
    if (!key) continue;
    if (!key->in_players) {
      if (e.s.name == "release_frame") {
        AddEvent(e, fps, r.Frame(b, "release_frame_estimate", path),
                 r.Frame(b, "release_frame_truth", path));
      } else if (const auto err = r.Frame(b, key->legacy_error_key, path)) {
        AddEvent(e, fps, *err, 0);  // only the error is stored: truth 0, estimate = error
      } else if (r.Number(b, "release_frame_truth", path)) {
        AddEvent(e, fps, std::nullopt, 0);  // a release to find, no estimate
      }
      continue;
    }
    if (!players) continue;
    const std::string ppath = path + "/players";
    if (events) {
      if (!events->contains(e.s.name)) continue;
      const std::string epath = ppath + "/events";
      const nlohmann::json& ev = r.Object(*events, e.s.name, epath);
      const std::string vpath = epath + "/" + e.s.name;
      const auto scorable = ev.find("scorable");
      if (scorable != ev.end() && !scorable->is_boolean())
        r.Refuse(vpath + "/scorable", "a boolean");
      AddEvent(e, fps, r.Frame(ev, "estimate_frame", vpath), r.Frame(ev, "truth_frame", vpath),
               scorable == ev.end() || scorable->get<bool>());
    } else if (const auto err = r.Frame(*players, key->legacy_error_key, ppath)) {
      AddEvent(e, fps, *err, 0);
    }
  }
}

void AddBatAndGloveSums(const Reader& r, const nlohmann::json& players, const std::string& ppath,
                        BlockSums& sums) {
  const nlohmann::json& bat = r.Object(players, "bat", ppath);
  sums.Count("bat_tip_and_base_within_10px",
             r.RequiredCount(bat, "tip_and_base_within", ppath + "/bat"),
             r.RequiredCount(bat, "swing_frames", ppath + "/bat"));
  const nlohmann::json& glove = r.Object(players, "glove", ppath);
  sums.Count("glove_within_10px", r.RequiredCount(glove, "within", ppath + "/glove"),
             r.RequiredCount(glove, "frames", ppath + "/glove"));
}

// The localization of each role: right, wrong, missing, out of view, swaps, joint error.
void AddLocalizationSums(const Reader& r, const nlohmann::json& players, const std::string& ppath,
                         BlockSums& sums) {
  const auto loc = players.find("localization");
  if (loc == players.end() || !loc->is_array()) r.Refuse(ppath + "/localization", "an array");
  for (size_t i = 0; i < loc->size(); ++i) {
    const nlohmann::json& l = (*loc)[i];
    const std::string lpath = fmt::format("{}/localization/{}", ppath, i);
    const auto role = l.find("role");
    if (!l.is_object() || role == l.end() || !role->is_string()) {
      r.Refuse(lpath + "/role", "a string");
    }
    const std::string prefix = role->get<std::string>() + "_";
    const long with_target = r.RequiredCount(l, "frames_with_target", lpath);
    sums.Count(prefix + "right_person", r.RequiredCount(l, "frames_right", lpath), with_target);
    sums.Count(prefix + "wrong_person", r.RequiredCount(l, "frames_wrong", lpath), with_target);
    sums.Count(prefix + "missing", r.RequiredCount(l, "frames_missing", lpath), with_target);
    if (r.Number(l, "frames_out_of_view", lpath)) {
      sums.Count(prefix + "found_while_out_of_view",
                 r.Number(l, "frames_out_of_view_found", lpath)
                     ? r.RequiredCount(l, "frames_out_of_view_found", lpath)
                     : 0,
                 r.RequiredCount(l, "frames_out_of_view", lpath));
    }
    sums.Value(prefix + "swaps", r.RequiredNumber(l, "swaps", lpath));
    if (const auto e = r.Number(l, "mean_joint_error_px", lpath)) {
      sums.Value(prefix + "mean_joint_error_px", *e);
    }
  }
}

void AddBlock(const Reader& r, const nlohmann::json& b, const std::string& path, BlockSums& sums) {
  ++sums.plays;
  AddBallSums(r, b, path, sums);
  const nlohmann::json* players = nullptr;
  if (b.contains("players") && !b["players"].is_null()) {
    players = &r.Object(b, "players", path);
    ++sums.plays_with_players;
  }
  const nlohmann::json* events = nullptr;
  if (players && players->contains("events")) {
    events = &r.Object(*players, "events", path + "/players");
  }
  AddEventSums(r, b, path, players, events, sums);
  if (!players) return;
  const std::string ppath = path + "/players";
  AddBatAndGloveSums(r, *players, ppath, sums);
  AddLocalizationSums(r, *players, ppath, sums);
}

// `v` formatted with `format`, or "-" for NaN (nothing to show).
std::string Fmt(fmt::format_string<double> format, double v) {
  if (std::isnan(v)) return "-";
  return fmt::format(format, v);
}

nlohmann::json NumberOrNull(double v) {
  return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v);
}

nlohmann::json ValueJson(const ValueSummary& v) {
  return {{"plays", v.plays},
          {"mean", NumberOrNull(v.mean)},
          {"mean_abs", NumberOrNull(v.mean_abs)},
          {"rms", NumberOrNull(v.rms)}};
}

}  // namespace

double EventSummary::ShareWithin() const {
  return plays_with_truth ? static_cast<double>(within) / plays_with_truth : kNaN;
}

double CountSummary::Share() const { return total ? static_cast<double>(count) / total : kNaN; }

std::map<std::string, EventTolerance> DefaultEventTolerances() {
  std::map<std::string, EventTolerance> out;
  for (const char* name : {"release_frame", "single_camera_release_frame", "release_from_arm"}) {
    out[name].frames = 1;
  }
  for (const char* name : {"first_movement", "first_movement_world", "first_movement_run"}) {
    out[name].frames = 2;
  }
  for (const char* name : {"batter_leg_lift", "batter_foot_down", "batter_first_step"}) {
    out[name].frames = 3;
  }
  return out;
}

std::map<std::string, EventTolerance> EventTolerancesFromArgs(
    const std::vector<std::string>& args) {
  std::map<std::string, EventTolerance> tolerances = DefaultEventTolerances();
  for (const std::string& arg : args) {
    const auto [name, tolerance] = ParseEventTolerance(arg);
    if (!tolerances.count(name)) {
      std::string names;
      for (const auto& [n, unused] : tolerances) names += (names.empty() ? "" : ", ") + n;
      throw InputError("--tolerance " + arg, "expected EVENT one of: " + names);
    }
    tolerances[name] = tolerance;
  }
  return tolerances;
}

bool EventTolerance::Within(int error_frames, double fps) const {
  if (!InSeconds()) return std::abs(error_frames) <= frames;
  // The small slack keeps 0.1 s at 30 fps at exactly 3 frames.
  return std::abs(error_frames) <= seconds * fps * (1 + 1e-9);
}

std::string EventTolerance::ToString() const {
  return InSeconds() ? fmt::format("{:g}s", seconds) : fmt::format("{}", frames);
}

std::pair<std::string, EventTolerance> ParseEventTolerance(const std::string& arg) {
  const size_t eq = arg.find('=');
  const std::string name = eq == std::string::npos ? "" : arg.substr(0, eq);
  const std::string value = eq == std::string::npos ? "" : arg.substr(eq + 1);
  if (name.empty() || value.empty()) {
    throw InputError("--tolerance " + arg,
                     "expected EVENT=FRAMES or EVENT=SECONDSs, e.g. batter_first_step=3 or "
                     "first_movement=0.067s");
  }
  EventTolerance t;
  const bool seconds = value.back() == 's';
  const std::string number = seconds ? value.substr(0, value.size() - 1) : value;
  size_t used = 0;
  try {
    if (seconds) {
      t.seconds = std::stod(number, &used);
    } else {
      const long frames = std::stol(number, &used);
      if (frames < 0 || frames > 1000000) used = 0;
      t.frames = static_cast<int>(frames);
    }
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != number.size() || number.empty() ||
      (seconds && !(std::isfinite(t.seconds) && t.seconds > 0))) {
    throw InputError("--tolerance " + arg,
                     seconds ? "expected a time in seconds > 0, e.g. 0.1s"
                             : "expected a whole number of frames >= 0 (or seconds, e.g. 0.1s)");
  }
  return {name, t};
}

namespace {

// The pitch values pooled over plays (multi_block.pitch of scores.json), in
// the summary's order; clock_offset_error_frames pools every estimated block.
const std::vector<std::string> kPitchValueNames = {"clock_offset_error_frames",
                                                   "plate_x_error_in",
                                                   "plate_z_error_in",
                                                   "plate_error_in",
                                                   "release_extension_error_ft",
                                                   "spin_rate_error_pct",
                                                   "spin_rate_equivalent_error_pct",
                                                   "spin_axis_error_deg"};

void AddPitch(const Reader& r, const nlohmann::json& pitch,
              std::map<std::string, ValueSums>* values) {
  const std::string path = "/multi_block/pitch";
  for (const std::string& name : kPitchValueNames) {
    if (name == "clock_offset_error_frames") {
      const auto it = pitch.find(name);
      if (it == pitch.end() || !it->is_object()) continue;
      for (const auto& [block, e] : it->items()) {
        if (const auto v = r.Number(*it, block, path + "/" + name)) (*values)[name].Add(*v);
      }
      continue;
    }
    if (const auto v = r.Number(pitch, name, path)) (*values)[name].Add(*v);
  }
}

}  // namespace

ScoreSummary SummarizeScores(const std::vector<nlohmann::json>& scores,
                             const std::vector<std::string>& sources,
                             const std::map<std::string, EventTolerance>& tolerances) {
  ScoreSummary out;
  out.sources = sources;
  std::vector<BlockSums> blocks;
  ValueSums multi_release, multi_start;
  std::map<std::string, ValueSums> multi_values;
  for (size_t i = 0; i < scores.size(); ++i) {
    const std::string source = i < sources.size() ? sources[i] : fmt::format("scores[{}]", i);
    const Reader r(source);
    const nlohmann::json& doc = scores[i];
    if (!doc.is_object() || !doc.contains("format") || doc["format"] != "legotracker.scores/1") {
      r.Refuse("/format", "\"legotracker.scores/1\"");
    }
    const auto jb = doc.find("blocks");
    if (jb == doc.end() || !jb->is_array()) r.Refuse("/blocks", "an array");
    for (size_t k = 0; k < jb->size(); ++k) {
      const nlohmann::json& b = (*jb)[k];
      const std::string path = fmt::format("/blocks/{}", k);
      const auto name = b.is_object() ? b.find("name") : b.end();
      if (!b.is_object() || name == b.end() || !name->is_string())
        r.Refuse(path + "/name", "a string");
      auto it = std::find_if(blocks.begin(), blocks.end(),
                             [&](const BlockSums& s) { return s.name == *name; });
      if (it == blocks.end()) {
        BlockSums s;
        s.name = name->get<std::string>();
        for (const EventKey& key : kEventKeys) {
          EventSums e;
          e.s.name = key.name;
          const auto t = tolerances.find(key.name);
          if (t != tolerances.end()) {
            e.s.tolerance_frames = t->second.frames;
            e.s.tolerance_s = t->second.seconds;
          }
          s.events.push_back(e);
        }
        blocks.push_back(s);
        it = blocks.end() - 1;
      }
      AddBlock(r, b, path, *it);
    }
    if (doc.contains("multi_block") && doc["multi_block"].is_object()) {
      const nlohmann::json& m = doc["multi_block"];
      if (const auto v = r.Number(m, "release_speed_error_mph", "/multi_block"))
        multi_release.Add(*v);
      if (const auto v = r.Number(m, "start_speed_error_mph", "/multi_block")) multi_start.Add(*v);
      if (m.contains("pitch") && m["pitch"].is_object()) AddPitch(r, m["pitch"], &multi_values);
    }
  }
  for (const BlockSums& s : blocks) {
    BlockSummary b;
    b.name = s.name;
    b.plays = s.plays;
    b.plays_with_players = s.plays_with_players;
    for (const EventSums& e : s.events) {
      if (e.s.plays_with_truth == 0 && e.s.false_estimates == 0 && e.s.not_scorable == 0) continue;
      EventSummary es = e.s;
      const ValueSummary v = e.errors.Summary(es.name);
      es.mean_error_frames = v.mean;
      es.mean_abs_error_frames = v.mean_abs;
      b.events.push_back(es);
    }
    for (const std::string& name : s.count_order) b.counts.push_back(s.counts.at(name));
    for (const std::string& name : s.value_order)
      b.values.push_back(s.values.at(name).Summary(name));
    out.blocks.push_back(b);
  }
  for (const std::string& name : kPitchValueNames) {
    const auto it = multi_values.find(name);
    out.multi_values.push_back(it == multi_values.end() ? ValueSums{}.Summary(name)
                                                        : it->second.Summary(name));
  }
  out.multi_release_speed_error_mph = multi_release.Summary("multi_release_speed_error_mph");
  out.multi_start_speed_error_mph = multi_start.Summary("multi_start_speed_error_mph");
  return out;
}

nlohmann::json ScoreSummary::ToJson() const {
  nlohmann::json jb = nlohmann::json::array();
  for (const BlockSummary& b : blocks) {
    nlohmann::json events = nlohmann::json::object();
    for (const EventSummary& e : b.events) {
      events[e.name] = {{"tolerance_frames", e.tolerance_frames},
                        {"tolerance_s", e.tolerance_s > 0 ? nlohmann::json(e.tolerance_s)
                                                          : nlohmann::json(nullptr)},
                        {"plays_with_truth", e.plays_with_truth},
                        {"estimated", e.estimated},
                        {"within", e.within},
                        {"share_within", NumberOrNull(e.ShareWithin())},
                        {"false_estimates", e.false_estimates},
                        {"not_scorable", e.not_scorable},
                        {"mean_error_frames", NumberOrNull(e.mean_error_frames)},
                        {"mean_abs_error_frames", NumberOrNull(e.mean_abs_error_frames)}};
    }
    nlohmann::json counts = nlohmann::json::object();
    for (const CountSummary& c : b.counts) {
      counts[c.name] = {{"count", c.count},
                        {"total", c.total},
                        {"plays", c.plays},
                        {"share", NumberOrNull(c.Share())}};
    }
    nlohmann::json values = nlohmann::json::object();
    for (const ValueSummary& v : b.values) values[v.name] = ValueJson(v);
    jb.push_back({{"name", b.name},
                  {"plays", b.plays},
                  {"plays_with_players", b.plays_with_players},
                  {"events", events},
                  {"counts", counts},
                  {"values", values}});
  }
  nlohmann::json out = {{"format", "legotracker.score_summary/1"},
                        {"sources", sources},
                        {"blocks", jb},
                        {"multi_block",
                         {{"release_speed_error_mph", ValueJson(multi_release_speed_error_mph)},
                          {"start_speed_error_mph", ValueJson(multi_start_speed_error_mph)}}}};
  for (const ValueSummary& v : multi_values) out["multi_block"][v.name] = ValueJson(v);
  return out;
}

std::string FormatScoreSummary(const ScoreSummary& s) {
  std::string out = fmt::format("{} score files\n", s.sources.size());
  for (const BlockSummary& b : s.blocks) {
    out += fmt::format("block {}: {} plays ({} with players)\n", b.name, b.plays,
                       b.plays_with_players);
    out +=
        fmt::format("  {:<28} {:>4} {:>9} {:>7} {:>8} {:>8} {:>6} {:>6} {:>6}\n", "event (frames)",
                    "tol", "within/n", "share", "mean", "mean|e|", "missed", "false", "n/s");
    for (const EventSummary& e : b.events) {
      // "±" is 2 bytes: printf's "%3s" gave it one space of padding.
      out += fmt::format("  {}  ±{} {} {} {} {} {:6} {:6} {:6}\n", PadRight(e.name, 28),
                         e.tolerance_s > 0 ? fmt::format("{:g}s", e.tolerance_s)
                                           : fmt::format("{}", e.tolerance_frames),
                         PadLeft(fmt::format("{}/{}", e.within, e.plays_with_truth), 9),
                         PadLeft(Fmt("{:.1f}%", 100 * e.ShareWithin()), 7),
                         PadLeft(Fmt("{:+.2f}", e.mean_error_frames), 8),
                         PadLeft(Fmt("{:.2f}", e.mean_abs_error_frames), 8),
                         e.plays_with_truth - e.estimated, e.false_estimates, e.not_scorable);
    }
    out += fmt::format("  {:<36} {:>17} {:>7} {:>6}\n", "share (pooled over plays)", "count/total",
                       "share", "plays");
    for (const CountSummary& c : b.counts) {
      out += fmt::format("  {} {} {} {:6}\n", PadRight(c.name, 36),
                         PadLeft(fmt::format("{}/{}", c.count, c.total), 17),
                         PadLeft(Fmt("{:.1f}%", 100 * c.Share()), 7), c.plays);
    }
    out += fmt::format("  {:<36} {:>9} {:>9} {:>9} {:>6}\n", "value (per play)", "mean", "mean|v|",
                       "rms", "plays");
    for (const ValueSummary& v : b.values) {
      out += fmt::format("  {} {} {} {} {:6}\n", PadRight(v.name, 36),
                         PadLeft(Fmt("{:+.3f}", v.mean), 9), PadLeft(Fmt("{:.3f}", v.mean_abs), 9),
                         PadLeft(Fmt("{:.3f}", v.rms), 9), v.plays);
    }
  }
  for (const ValueSummary* v : {&s.multi_release_speed_error_mph, &s.multi_start_speed_error_mph}) {
    if (v->plays == 0) continue;
    out += fmt::format("{}: mean {:+.3f}, mean|v| {:.3f}, rms {:.3f} over {} plays\n", v->name,
                       v->mean, v->mean_abs, v->rms, v->plays);
  }
  for (const ValueSummary& v : s.multi_values) {
    if (v.plays == 0) continue;
    out += fmt::format("multi_{}: mean {:+.3f}, mean|v| {:.3f}, rms {:.3f} over {}\n", v.name,
                       v.mean, v.mean_abs, v.rms, v.plays);
  }
  return out;
}

std::vector<std::string> FindScoreFiles(const std::vector<std::string>& paths) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  for (const std::string& p : paths) {
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) {
      out.push_back(p);
      continue;
    }
    if (!fs::is_directory(p, ec)) throw InputError(p, "no such file or directory");
    const fs::path own = fs::path(p) / "scores.json";
    if (fs::is_regular_file(own, ec)) {
      out.push_back(own.string());
      continue;
    }
    std::vector<std::string> found;
    for (const fs::directory_entry& e : fs::directory_iterator(p, ec)) {
      const fs::path f = e.path() / "scores.json";
      if (e.is_directory(ec) && fs::is_regular_file(f, ec)) found.push_back(f.string());
    }
    if (found.empty()) {
      throw InputError(p, "holds no scores.json, nor do its immediate subdirectories");
    }
    std::sort(found.begin(), found.end());
    out.insert(out.end(), found.begin(), found.end());
  }
  return out;
}

}  // namespace lego
