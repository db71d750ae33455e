#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "eval/cli/cli_common.h"
#include "eval/cli/verbs.h"
#include "eval/place/layout_prediction.h"
#include "eval/place/layout_search.h"
#include "eval/place/placement_maps.h"
#include "eval/place/placement_spec.h"
#include "eval/place/placement_verification.h"
#include "eval/sets/render_cache.h"
#include "tracker/core/elapsed.h"
#include "tracker/core/image_io.h"
#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/output_stage.h"
#include "tracker/core/units.h"

namespace lego::cli {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double HfovDeg(const Camera& c) { return 2 * std::atan(0.5 * c.width / c.fx) * 180 / kPi; }

// Per candidate, the mean over plays of a view quantity (NaN when no play sees the ball).
std::vector<double> MeanOverPlays(const std::vector<std::vector<CandidateView>>& views,
                                  size_t candidates,
                                  const std::function<double(const CandidateView&)>& f,
                                  bool only_visible) {
  std::vector<double> out(candidates, kNaN);
  for (size_t c = 0; c < candidates; ++c) {
    double sum = 0;
    int n = 0;
    for (const auto& play : views) {
      if (only_visible && play[c].visible_frames == 0) continue;
      sum += f(play[c]);
      ++n;
    }
    if (n > 0) out[c] = sum / n;
  }
  return out;
}

nlohmann::json CandidateJson(const PlacementSpec& spec, const PlacementCandidate& c) {
  return {{"index", c.index},
          {"region", c.region},
          {"camera_model", spec.cameras[c.model].name},
          {"position_m", {c.position_m.x(), c.position_m.y(), c.position_m.z()}},
          {"hfov_deg", HfovDeg(c.camera)}};
}

std::string Num(double v, const char* f = "{:.3f}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(f), v) : std::string("-");
}

struct PlaceArgs {
  std::string spec_file, out, cache;
  int verify = 0;
  int verify_plays = 20;
  int64_t verify_seed = -1;
  CommonOptions common;
};

void RunPlace(const PlaceArgs& args) {
  const auto t0 = Clock::now();
  const PlacementSpec spec = LoadPlacementSpec(args.spec_file);
  if (args.verify < 0) throw InputError("--verify", "expected a number of layouts >= 0");
  if (args.verify_plays < 1) throw InputError("--verify-plays", "expected at least 1 play");
  const std::vector<PlacementCandidate> candidates = PlacementCandidates(spec);
  if (candidates.empty()) {
    throw InputError(spec.file + ":/mounts",
                     "expected at least one mount point that a camera model can frame the "
                     "framing points from; got none");
  }
  spdlog::info("place: {} candidates ({} camera models), {} plays of {}", candidates.size(),
               spec.cameras.size(), spec.count, spec.family);
  const std::vector<PlacementPlay> plays = SamplePlacementPlays(spec, args.common.threads);
  const auto t_views = Clock::now();
  const auto views =
      ComputeCandidateViews(spec, plays, candidates, args.common.threads, [&](int done, int total) {
        spdlog::info("place: visibility {}/{} plays, {:.0f} s", done, total, SecondsSince(t_views));
      });
  const double views_s = SecondsSince(t_views);
  const LayoutPredictor predictor(spec, plays, views);
  const auto t_search = Clock::now();
  int last_logged = 0;
  const std::vector<LayoutPrediction> ranked =
      SearchLayouts(spec, candidates, predictor, args.common.threads, [&](int done, int total) {
        if (done - last_logged >= std::max(1, total / 10) || done == total) {
          last_logged = done;
          spdlog::info("place: search {}/{} starts, {:.0f} s", done, total, SecondsSince(t_search));
        }
      });
  const double search_s = SecondsSince(t_search);
  if (ranked.empty())
    throw InputError(spec.file, "expected at least one layout; the search found none");

  // Per candidate, alone and as the second block of the best layout's first.
  const size_t n = candidates.size();
  const int first = ranked[0].candidates[0];
  std::vector<double> second_speed(n, kNaN), second_sd(n, kNaN), second_plate(n, kNaN),
      second_angle(n, kNaN);
  for (size_t c = 0; c < n; ++c) {
    if (static_cast<int>(c) == first) continue;
    const LayoutPrediction p = predictor.Predict({first, static_cast<int>(c)});
    if (p.fit_share > 0) {
      second_speed[c] = p.release_speed_rms_mph;
      second_sd[c] = p.release_speed_sd_mph;
      second_plate[c] = p.plate_rms_in;
      second_angle[c] = p.triangulation_angle_deg;
    }
  }
  const auto visible_share = MeanOverPlays(
      views, n,
      [](const CandidateView& v) {
        return v.flight_frames ? static_cast<double>(v.visible_frames) / v.flight_frames : 0.0;
      },
      false);
  const auto detections = MeanOverPlays(
      views, n, [](const CandidateView& v) { return v.expected_detections; }, false);
  const auto diameter = MeanOverPlays(
      views, n, [](const CandidateView& v) { return v.mean_diameter_px; }, true);
  const auto motion = MeanOverPlays(
      views, n, [](const CandidateView& v) { return v.mean_motion_px; }, true);
  const auto blur = MeanOverPlays(
      views, n, [](const CandidateView& v) { return v.mean_blur_px; }, true);
  const auto sigma = MeanOverPlays(
      views, n, [](const CandidateView& v) { return v.mean_sigma_px; }, true);
  const auto pitcher = MeanOverPlays(
      views, n, [](const CandidateView& v) { return v.pitcher_coverage; }, false);
  const auto batter = MeanOverPlays(
      views, n, [](const CandidateView& v) { return v.batter_coverage; }, false);

  std::vector<LayoutMeasurement> measured;
  const uint64_t verify_seed =
      args.verify_seed >= 0 ? static_cast<uint64_t>(args.verify_seed) : spec.seed + 1000;
  if (args.verify > 0) {
    const std::vector<LayoutPrediction> top(
        ranked.begin(), ranked.begin() + std::min<size_t>(args.verify, ranked.size()));
    measured = MeasureLayouts(spec, candidates, top, verify_seed, args.verify_plays,
                              RenderCacheDir(args.cache), args.common.threads);
  }

  // Outputs, all or nothing.
  const fs::path dir(args.out);
  FileSetStage stage;
  WriteJsonFileAtomic(stage.Path((dir / "family.json").string()), spec.family_doc);
  nlohmann::json layouts = nlohmann::json::array();
  for (size_t r = 0; r < ranked.size(); ++r) {
    nlohmann::json l = ranked[r].ToJson();
    l["rank"] = r + 1;
    l["blocks"] = nlohmann::json::array();
    for (size_t b = 0; b < ranked[r].candidates.size(); ++b) {
      const PlacementCandidate& c = candidates[ranked[r].candidates[b]];
      nlohmann::json block = CandidateJson(spec, c);
      block["block"] = CandidateBlockJson(spec, c, fmt::format("block{}", b + 1));
      l["blocks"].push_back(block);
    }
    const std::string scene_name = fmt::format("layout_{}.scene.json", r + 1);
    const std::string set_name = fmt::format("layout_{}.set.json", r + 1);
    l["scene_file"] = scene_name;
    l["set_file"] = set_name;
    if (r < measured.size()) l["measured"] = measured[r].ToJson();
    layouts.push_back(l);
    WriteJsonFileAtomic(stage.Path((dir / scene_name).string()),
                        LayoutScene(spec, plays[0].scene, candidates, ranked[r].candidates));
    WriteJsonFileAtomic(stage.Path((dir / set_name).string()),
                        LayoutSceneSet(spec, candidates, ranked[r].candidates, "family.json",
                                       verify_seed, args.verify_plays));
  }
  const double total_s = SecondsSince(t0);
  nlohmann::json result = {
      {"format", "legotracker.placement_result/1"},
      {"spec", spec.file},
      {"family", spec.family},
      {"plays", spec.count},
      {"seed", spec.seed},
      {"candidates", n},
      {"blocks", spec.blocks},
      {"objective",
       spec.objective == PlacementObjective::kReleaseSpeed ? "release_speed" : "plate_location"},
      {"detection_error_model", spec.detection_errors_source},
      {"seconds", {{"visibility", views_s}, {"search", search_s}, {"total", total_s}}},
      {"layouts", layouts}};
  if (!measured.empty()) {
    result["verification"] = {{"seed", verify_seed}, {"plays", args.verify_plays}};
  }
  WriteJsonFileAtomic(stage.Path((dir / "layouts.json").string()), result);

  {
    std::ofstream csv(stage.Path((dir / "candidates.csv").string()));
    csv << "index,region,camera_model,x_m,y_m,z_m,hfov_deg,ball_visible_share,expected_detections,"
           "ball_diameter_px,ball_motion_px,ball_blur_px,sigma_px,pitcher_coverage,batter_coverage,"
           "second_block_release_speed_rms_mph,second_block_release_speed_sd_mph,"
           "second_block_plate_rms_in,"
           "second_block_triangulation_deg\n";
    for (size_t c = 0; c < n; ++c) {
      const PlacementCandidate& k = candidates[c];
      auto f = [](double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string(); };
      csv << fmt::format(
          "{},{},{},{:.3f},{:.3f},{:.3f},{:.3f},{},{},{},{},{},{},{},{},{},{},{},{}\n", c, k.region,
          spec.cameras[k.model].name, k.position_m.x(), k.position_m.y(), k.position_m.z(),
          HfovDeg(k.camera), f(visible_share[c]), f(detections[c]), f(diameter[c]), f(motion[c]),
          f(blur[c]), f(sigma[c]), f(pitcher[c]), f(batter[c]), f(second_speed[c]), f(second_sd[c]),
          f(second_plate[c]), f(second_angle[c]));
    }
  }
  const std::vector<int> best_blocks = ranked[0].candidates;
  // Each map with its file name.
  const std::vector<std::pair<std::string, PlacementMap>> maps = {
      {"map_second_block_release_speed.png",
       {"predicted release-speed RMS with a second block (first: 1)",
        "mph",
        second_speed,
        true,
        {first}}},
      {"map_second_block_release_speed_sd.png",
       {"predicted release-speed sd (2D noise only) with a second block (first: 1)",
        "mph",
        second_sd,
        true,
        {first}}},
      {"map_second_block_plate.png",
       {"predicted plate-location RMS with a second block (first: 1)",
        "in",
        second_plate,
        true,
        {first}}},
      {"map_second_block_angle.png",
       {"triangulation angle with the first block (1)", "deg", second_angle, false, {first}}},
      {"map_ball_visible_share.png",
       {"ball visible in flight (share of frames), best layout circled", "", visible_share, false,
        best_blocks}},
      {"map_ball_diameter.png",
       {"ball image diameter (mean over visible frames)", "px", diameter, false, best_blocks}},
      {"map_ball_motion.png", {"ball motion per frame", "px", motion, false, best_blocks}},
      {"map_ball_blur.png", {"ball blur streak", "px", blur, true, best_blocks}},
      {"map_pitcher_coverage.png",
       {"pitcher's joints visible in the delivery (share)", "", pitcher, false, best_blocks}},
      {"map_batter_coverage.png",
       {"batter's joints visible in the pitch (share)", "", batter, false, best_blocks}}};
  for (const auto& [name, map] : maps) {
    WriteBgrPng(stage.Path((dir / name).string()), DrawPlacementMap(candidates, map));
  }

  if (!measured.empty()) {
    std::ofstream csv(stage.Path((dir / "verification.csv").string()));
    csv << "rank,predicted_release_speed_rms_mph,measured_release_speed_rms_mph,ratio,"
           "predicted_fit_share,measured_fit_share,predicted_plate_rms_in,measured_plate_rms_in\n";
    for (size_t r = 0; r < measured.size(); ++r) {
      const double ratio = ranked[r].release_speed_rms_mph / measured[r].release_speed_rms_mph;
      csv << fmt::format("{},{:.4f},{:.4f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f}\n", r + 1,
                         ranked[r].release_speed_rms_mph, measured[r].release_speed_rms_mph, ratio,
                         ranked[r].fit_share,
                         static_cast<double>(measured[r].fitted) / measured[r].plays,
                         ranked[r].plate_rms_in, measured[r].plate_rms_in);
    }
  }
  stage.Commit();

  fmt::print(
      "place: {} candidates, {} plays, visibility {:.0f} s, search {:.0f} s, total {:.0f} s\n", n,
      spec.count, views_s, search_s, SecondsSince(t0));
  fmt::print("{:>4}  {:>9}  {:>8}  {:>8}  {:>8}  {:>8}  {:>6}  {}\n", "rank", "speed_mph", "sd_mph",
             "bias_mph", "plate_in", "fit", "angle", "blocks (x, y, z m; hfov deg)");
  for (size_t r = 0; r < ranked.size(); ++r) {
    std::string blocks;
    for (int c : ranked[r].candidates) {
      const PlacementCandidate& k = candidates[c];
      blocks += fmt::format("({:.0f}, {:.0f}, {:.1f}; {:.0f})  ", k.position_m.x(),
                            k.position_m.y(), k.position_m.z(), HfovDeg(k.camera));
    }
    fmt::print("{:>4}  {:>9}  {:>8}  {:>8}  {:>8}  {:>8}  {:>6}  {}\n", r + 1,
               Num(ranked[r].release_speed_rms_mph), Num(ranked[r].release_speed_sd_mph),
               Num(ranked[r].release_speed_bias_rms_mph), Num(ranked[r].plate_rms_in, "{:.2f}"),
               Num(ranked[r].fit_share, "{:.2f}"), Num(ranked[r].triangulation_angle_deg, "{:.0f}"),
               blocks);
  }
  if (!measured.empty()) {
    fmt::print("verification on {} fresh plays (seed {}): release-speed RMS, mph\n",
               args.verify_plays, verify_seed);
    fmt::print("{:>4}  {:>9}  {:>9}  {:>6}  {:>7}\n", "rank", "predicted", "measured", "ratio",
               "fitted");
    for (size_t r = 0; r < measured.size(); ++r) {
      fmt::print("{:>4}  {:>9}  {:>9}  {:>6}  {:>3}/{}\n", r + 1,
                 Num(ranked[r].release_speed_rms_mph), Num(measured[r].release_speed_rms_mph),
                 Num(ranked[r].release_speed_rms_mph / measured[r].release_speed_rms_mph, "{:.2f}"),
                 measured[r].fitted, measured[r].plays);
    }
  }
  fmt::print("wrote {}\n", (dir / "layouts.json").string());
}

}  // namespace

Action AddPlaceVerb(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "place",
      "Plan where to mount camera blocks. The spec (legotracker.placement/1, docs/formats.md)\n"
      "names the mount regions (grids or points, heights absolute or above the stands), the\n"
      "camera models (size, fixed lens or zoom range, fps, shutter), the plays (a scene family),\n"
      "the number of blocks and the objective (release-speed or plate-location error). Without\n"
      "rendering, every candidate is ray-cast (Embree, stadium and people) on every sampled play\n"
      "for the ball's visibility, image size, motion and blur and the players' visibility; the\n"
      "2D detection error model measured from renders (`detection-errors`) is propagated\n"
      "through the fit's covariance to each layout's 3D error; a greedy search then local moves\n"
      "rank the layouts. Writes layouts.json, layout_N.scene.json (takes `run`),\n"
      "layout_N.set.json (takes `regress`, `set render`), candidates.csv and map_*.png into\n"
      "--out. --verify K renders the top K layouts on --verify-plays fresh plays and tracks them\n"
      "with the real tracker: predicted beside measured (verification.csv).");
  auto args = std::make_shared<PlaceArgs>();
  cmd->add_option("spec", args->spec_file, "Placement spec (legotracker.placement/1)")->required();
  cmd->add_option("-o,--out", args->out, "Output folder")->required();
  cmd->add_option("--verify", args->verify, "Render and track the top K layouts")
      ->capture_default_str();
  cmd->add_option("--verify-plays", args->verify_plays, "Plays per verified layout")
      ->capture_default_str();
  cmd->add_option("--verify-seed", args->verify_seed,
                  "Seed of the verification plays (default: the spec's seed + 1000, fresh plays)");
  cmd->add_option("--cache", args->cache, "Render cache folder (default: see `set --help`)");
  AddCommonOptions(*cmd, args->common);
  return [=] {
    ApplyThreadLimit(args->common.threads);
    RunPlace(*args);
  };
}

}  // namespace lego::cli
