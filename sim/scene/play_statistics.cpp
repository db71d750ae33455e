#include "sim/scene/play_statistics.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "sim/physics/pitch_types.h"
#include "sim/truth/truth.h"
#include "tracker/core/event_names.h"
#include "tracker/core/pitchfx_model.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

// Statcast averages of REFERENCE.md ("Pitch types"), right-handers, where it
// gives them: induced vertical break and horizontal break, inches.
struct ReferenceBreak {
  const char* code;
  double ivb_in, hb_in;
};
constexpr ReferenceBreak kReferenceBreaks[] = {
    {"FF", 15.7, -3.2}, {"SI", 7.8, -6.9},  {"FT", 7.8, -6.9}, {"FC", 7.7, -1.5},
    {"SL", 1.6, 3.1},   {"CU", -9.4, -3.8}, {"CH", 5.7, 4.8},  {"FS", 3.0, NAN}};

const ReferenceBreak* ReferenceBreakOf(const std::string& code) {
  for (const auto& r : kReferenceBreaks) {
    if (code == r.code) return &r;
  }
  return nullptr;
}

std::optional<double> Interval(const Play& play, Event from, Event to) {
  const auto a = play.EventTime(EventName(from)), b = play.EventTime(EventName(to));
  if (!a || !b) return std::nullopt;
  return *b - *a;
}

std::string Fixed(double v, int decimals) { return fmt::format("{:.{}f}", v, decimals); }

// `s` padded with spaces on the right to `width` bytes (printf's "%-<width>s":
// the table's columns are counted in bytes, "±" and "→" being 2 and 3).
std::string Left(const std::string& s, size_t width) {
  return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
}

nlohmann::json SpreadToJson(const Spread& s) {
  if (s.n == 0) return nullptr;
  return {{"n", s.n}, {"mean", s.mean}, {"sd", s.sd}, {"min", s.min}, {"max", s.max}};
}

nlohmann::json Optional(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

std::string EventOrderViolation(const std::vector<PlayEvent>& events, bool has_people) {
  auto check_chain = [&](const std::vector<Event>& chain, bool all_required) -> std::string {
    std::optional<double> last_time;
    const char* last_name = nullptr;
    for (const Event event : chain) {
      const char* name = EventName(event);
      const auto t = EventTimeIn(events, name);
      if (!t) {
        if (all_required) return std::string(name) + " is missing";
        continue;
      }
      if (last_time && !(*last_time < *t)) {
        return std::string(last_name) + " (" + Fixed(*last_time, 4) + " s) is not before " + name +
               " (" + Fixed(*t, 4) + " s)";
      }
      last_time = t;
      last_name = name;
    }
    return "";
  };
  const std::vector<Event> flight = {Event::kBallRelease, Event::kBallPlateCrossing};
  if (!has_people) return check_chain(flight, false);
  std::string v = check_chain({Event::kPitcherFirstMovement, Event::kPitcherLegPeak,
                               Event::kPitcherFootPlant, Event::kBallRelease},
                              true);
  if (v.empty()) v = check_chain(flight, false);
  if (v.empty()) {
    v = check_chain({Event::kBatterLegLift, Event::kBatterFootDown, Event::kSwingStart,
                     Event::kBatBallContact, Event::kBatterFirstStep},
                    false);
  }
  return v;
}

PlaySummary SummarisePlay(const Scene& scene, const Play& play) {
  PlaySummary s;
  s.scene_file = scene.file;
  s.pitch_type = play.pitch_type();
  s.position = play.pitching_position();
  s.outcome = play.outcome();
  const bool left = scene.play && scene.play->pitcher.hand == Hand::kLeft;
  s.hand = scene.play ? (left ? "left" : "right") : "";
  const BallFlight& flight = play.pitch_flight();
  s.release_speed_mph = MpsToMph(flight.VelocityAt(flight.StartTime()).norm());
  s.spin_rpm = scene.pitch.spin_rpm;
  if (const auto fit = FitTruePitchFx(flight)) {
    s.start_speed_mph = MpsToMph(fit->StartSpeed());
    const Eigen::Vector2d pfx = fit->PfxInches();
    s.pfx_x_in = pfx.x();
    s.pfx_z_in = pfx.y();
    const auto plate = flight.TimeAtY(kPitchFxPlateY);
    if (plate) {
      const double t = *plate - flight.StartTime();
      s.induced_vertical_break_in =
          MetersToInches(0.5 * (fit->a_m_s2.z() + kStandardGravity) * t * t);
      const double hb = MetersToInches(0.5 * fit->a_m_s2.x() * t * t);
      s.horizontal_break_in = left ? -hb : hb;
    }
  }
  s.first_movement_to_release_s = Interval(play, Event::kPitcherFirstMovement, Event::kBallRelease);
  s.leg_peak_to_release_s = Interval(play, Event::kPitcherLegPeak, Event::kBallRelease);
  s.foot_plant_to_release_s = Interval(play, Event::kPitcherFootPlant, Event::kBallRelease);
  if (const auto plate = flight.TimeAtY(kPitchFxPlateY)) {
    s.release_to_plate_s = *plate - flight.StartTime();
  }
  s.swing_start_to_contact_s = Interval(play, Event::kSwingStart, Event::kBatBallContact);
  s.event_order_violation = EventOrderViolation(play.events(), play.has_people());
  return s;
}

Spread SpreadOf(const std::vector<double>& values) {
  Spread s;
  s.n = static_cast<int>(values.size());
  if (s.n == 0) return s;
  s.min = s.max = values[0];
  double sum = 0;
  for (double v : values) {
    sum += v;
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
  }
  s.mean = sum / s.n;
  if (s.n > 1) {
    double ss = 0;
    for (double v : values) ss += (v - s.mean) * (v - s.mean);
    s.sd = std::sqrt(ss / (s.n - 1));
  }
  return s;
}

std::vector<PlayGroupStats> GroupPlays(const std::vector<PlaySummary>& plays) {
  std::vector<PlayGroupStats> groups;
  std::vector<std::string> order;
  for (const auto& t : PitchTypeTable()) order.push_back(t.code);
  for (const PlaySummary& p : plays) {
    if (std::find(order.begin(), order.end(), p.pitch_type) == order.end()) {
      order.push_back(p.pitch_type);
    }
  }
  for (const std::string& type : order) {
    for (const char* position : {"windup", "stretch", ""}) {
      std::vector<const PlaySummary*> members;
      for (const PlaySummary& p : plays) {
        if (p.pitch_type == type && p.position == position) members.push_back(&p);
      }
      if (members.empty()) continue;
      PlayGroupStats g;
      g.pitch_type = type;
      g.position = position;
      g.plays = static_cast<int>(members.size());
      auto spread = [&](auto get) {
        std::vector<double> v;
        for (const PlaySummary* p : members) {
          const std::optional<double> x = get(*p);
          if (x) v.push_back(*x);
        }
        return SpreadOf(v);
      };
      using O = std::optional<double>;
      g.release_speed_mph = spread([](const PlaySummary& p) { return O(p.release_speed_mph); });
      g.spin_rpm = spread([](const PlaySummary& p) { return O(p.spin_rpm); });
      g.induced_vertical_break_in =
          spread([](const PlaySummary& p) { return O(p.induced_vertical_break_in); });
      g.horizontal_break_in = spread([](const PlaySummary& p) { return O(p.horizontal_break_in); });
      g.pfx_x_in = spread([](const PlaySummary& p) { return O(p.pfx_x_in); });
      g.pfx_z_in = spread([](const PlaySummary& p) { return O(p.pfx_z_in); });
      g.first_movement_to_release_s =
          spread([](const PlaySummary& p) { return p.first_movement_to_release_s; });
      g.release_to_plate_s = spread([](const PlaySummary& p) { return p.release_to_plate_s; });
      groups.push_back(g);
    }
  }
  return groups;
}

nlohmann::json PlayStatisticsToJson(const std::vector<PlaySummary>& plays,
                                    const std::vector<PlayGroupStats>& groups) {
  nlohmann::json out = {{"format", "legotracker.play_stats/1"}};
  nlohmann::json jp = nlohmann::json::array();
  for (const PlaySummary& p : plays) {
    jp.push_back({{"scene_file", p.scene_file},
                  {"pitch_type", p.pitch_type},
                  {"pitching_position", p.position},
                  {"hand", p.hand},
                  {"outcome", p.outcome},
                  {"release_speed_mph", p.release_speed_mph},
                  {"spin_rpm", p.spin_rpm},
                  {"start_speed_mph", p.start_speed_mph},
                  {"pfx_x_in", p.pfx_x_in},
                  {"pfx_z_in", p.pfx_z_in},
                  {"induced_vertical_break_in", p.induced_vertical_break_in},
                  {"horizontal_break_in", p.horizontal_break_in},
                  {"first_movement_to_release_s", Optional(p.first_movement_to_release_s)},
                  {"leg_peak_to_release_s", Optional(p.leg_peak_to_release_s)},
                  {"foot_plant_to_release_s", Optional(p.foot_plant_to_release_s)},
                  {"release_to_plate_s", Optional(p.release_to_plate_s)},
                  {"swing_start_to_contact_s", Optional(p.swing_start_to_contact_s)},
                  {"event_order_violation", p.event_order_violation}});
  }
  out["plays"] = jp;
  nlohmann::json jg = nlohmann::json::array();
  for (const PlayGroupStats& g : groups) {
    nlohmann::json ref = nlohmann::json::object();
    for (const auto& t : PitchTypeTable()) {
      if (t.code == g.pitch_type) {
        ref["speed_mph"] = t.speed_mph_mean;
        ref["spin_rpm"] = t.spin_rpm_mean;
      }
    }
    if (const ReferenceBreak* r = ReferenceBreakOf(g.pitch_type)) {
      ref["induced_vertical_break_in"] = r->ivb_in;
      if (!std::isnan(r->hb_in)) ref["horizontal_break_in"] = r->hb_in;
    }
    jg.push_back({{"pitch_type", g.pitch_type},
                  {"pitching_position", g.position},
                  {"plays", g.plays},
                  {"release_speed_mph", SpreadToJson(g.release_speed_mph)},
                  {"spin_rpm", SpreadToJson(g.spin_rpm)},
                  {"induced_vertical_break_in", SpreadToJson(g.induced_vertical_break_in)},
                  {"horizontal_break_in", SpreadToJson(g.horizontal_break_in)},
                  {"pfx_x_in", SpreadToJson(g.pfx_x_in)},
                  {"pfx_z_in", SpreadToJson(g.pfx_z_in)},
                  {"first_movement_to_release_s", SpreadToJson(g.first_movement_to_release_s)},
                  {"release_to_plate_s", SpreadToJson(g.release_to_plate_s)},
                  {"reference_statcast", ref}});
  }
  out["groups"] = jg;
  return out;
}

std::string FormatPlayStatistics(const std::vector<PlaySummary>& plays,
                                 const std::vector<PlayGroupStats>& groups) {
  auto ms = [](const Spread& s, int decimals) {
    if (s.n == 0) return std::string("-");
    return Fixed(s.mean, decimals) + "±" + Fixed(s.sd, decimals);
  };
  // One row of the table, its columns as printf's "%-4s %-8s %4s  %-17s %-15s
  // %-17s %-16s %-11s %-11s\n".
  auto row = [](const std::string& type, const std::string& position, const std::string& n,
                const std::string& speed, const std::string& spin, const std::string& ivb,
                const std::string& hb, const std::string& first_to_release,
                const std::string& release_to_plate) {
    return fmt::format("{} {} {:>4}  {} {} {} {} {} {}\n", Left(type, 4), Left(position, 8), n,
                       Left(speed, 17), Left(spin, 15), Left(ivb, 17), Left(hb, 16),
                       Left(first_to_release, 11), Left(release_to_plate, 11));
  };
  std::string out = row("type", "position", "n", "speed mph (ref)", "spin rpm (ref)",
                        "IVB in (ref)", "HB in (ref)", "1st mv→rel s", "rel→plate s");
  for (const PlayGroupStats& g : groups) {
    std::string speed_ref = "", spin_ref = "", ivb_ref = "", hb_ref = "";
    for (const auto& t : PitchTypeTable()) {
      if (t.code == g.pitch_type) {
        speed_ref = " (" + Fixed(t.speed_mph_mean, 1) + ")";
        spin_ref = " (" + Fixed(t.spin_rpm_mean, 0) + ")";
      }
    }
    if (const ReferenceBreak* r = ReferenceBreakOf(g.pitch_type)) {
      ivb_ref = " (" + Fixed(r->ivb_in, 1) + ")";
      if (!std::isnan(r->hb_in)) hb_ref = " (" + Fixed(r->hb_in, 1) + ")";
    }
    out += row(g.pitch_type, g.position.empty() ? "-" : g.position, fmt::format("{}", g.plays),
               ms(g.release_speed_mph, 1) + speed_ref, ms(g.spin_rpm, 0) + spin_ref,
               ms(g.induced_vertical_break_in, 1) + ivb_ref, ms(g.horizontal_break_in, 1) + hb_ref,
               ms(g.first_movement_to_release_s, 2), ms(g.release_to_plate_s, 3));
  }
  // Delivery times by position over all types: the 0.9–1.6 s windup bound.
  for (const char* position : {"windup", "stretch"}) {
    std::vector<double> v;
    for (const PlaySummary& p : plays) {
      if (p.position == position && p.first_movement_to_release_s) {
        v.push_back(*p.first_movement_to_release_s);
      }
    }
    const Spread s = SpreadOf(v);
    if (s.n == 0) continue;
    out += fmt::format(
        "{}: first movement to release {:.2f} ± {:.2f} s (min {:.2f}, max {:.2f}, "
        "n {})\n",
        position, s.mean, s.sd, s.min, s.max, s.n);
  }
  int violations = 0;
  for (const PlaySummary& p : plays) violations += !p.event_order_violation.empty();
  out += fmt::format("event order holds in {} of {} plays\n",
                     static_cast<int>(plays.size()) - violations, static_cast<int>(plays.size()));
  for (const PlaySummary& p : plays) {
    if (!p.event_order_violation.empty()) {
      out += "  " + p.scene_file + ": " + p.event_order_violation + "\n";
    }
  }
  return out;
}

}  // namespace lego
