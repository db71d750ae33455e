#include "eval/place/placement_verification.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>

#include "eval/sets/scene_set.h"
#include "eval/sets/set_scoring.h"
#include "sim/scene/scene_sampling.h"

namespace lego {
namespace {

nlohmann::json LayoutBlocks(const PlacementSpec& spec,
                            const std::vector<PlacementCandidate>& candidates,
                            const std::vector<int>& layout) {
  nlohmann::json blocks = nlohmann::json::array();
  for (size_t i = 0; i < layout.size(); ++i) {
    blocks.push_back(
        CandidateBlockJson(spec, candidates.at(layout[i]), fmt::format("block{}", i + 1)));
  }
  return blocks;
}

double Rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return v.empty() ? NAN : std::sqrt(s / v.size());
}

}  // namespace

nlohmann::json LayoutScene(const PlacementSpec& spec, const nlohmann::json& play_scene,
                           const std::vector<PlacementCandidate>& candidates,
                           const std::vector<int>& layout) {
  nlohmann::json scene = play_scene;
  scene["blocks"] = LayoutBlocks(spec, candidates, layout);
  return scene;
}

nlohmann::json LayoutSceneSet(const PlacementSpec& spec,
                              const std::vector<PlacementCandidate>& candidates,
                              const std::vector<int>& layout, const std::string& family_path,
                              uint64_t seed, int count) {
  const nlohmann::json entry = {{"description", "the layout's blocks over the spec's play family"},
                                {"family", family_path},
                                {"seed", seed},
                                {"count", count},
                                {"patch", {{"blocks", LayoutBlocks(spec, candidates, layout)}}}};
  return {{"format", "legotracker.scene_set/1"},
          {"description", fmt::format("written by legotracker place from {}", spec.file)},
          {"scenes", nlohmann::json::array({entry})}};
}

nlohmann::json LayoutMeasurement::ToJson() const {
  auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
  return {{"plays", plays},
          {"fitted", fitted},
          {"release_speed_rms_mph", num(release_speed_rms_mph)},
          {"release_speed_mean_mph", num(release_speed_mean_mph)},
          {"plate_rms_in", num(plate_rms_in)},
          {"release_speed_errors_mph", release_speed_errors_mph}};
}

std::vector<LayoutMeasurement> MeasureLayouts(const PlacementSpec& spec,
                                              const std::vector<PlacementCandidate>& candidates,
                                              const std::vector<LayoutPrediction>& layouts,
                                              uint64_t seed, int count,
                                              const std::string& cache_dir, int threads) {
  std::vector<LayoutMeasurement> out;
  for (size_t l = 0; l < layouts.size(); ++l) {
    SceneSet set;
    set.file = fmt::format("{} (layout {})", spec.file, l + 1);
    for (int i = 0; i < count; ++i) {
      SetScene s;
      s.name = fmt::format("layout{}_{:04d}", l + 1, i);
      s.source = fmt::format("{} (seed {}, draw {}) with layout {}", spec.family, seed, i, l + 1);
      s.scene = LayoutScene(spec, SampleConcreteScene(spec.family_doc, seed, i, spec.family),
                            candidates, layouts[l].candidates);
      set.scenes.push_back(std::move(s));
    }
    SetScoringOptions options;
    options.cache_dir = cache_dir;
    options.threads = threads;
    const std::vector<ScoredPlay> scored = ScoreSceneSet(set, options);
    LayoutMeasurement m;
    m.plays = count;
    std::vector<double> plate;
    double sum = 0;
    for (const ScoredPlay& p : scored) {
      const nlohmann::json& mb = p.scores.at("multi_block");
      const nlohmann::json& e = mb.at("release_speed_error_mph");
      if (e.is_number()) {
        m.release_speed_errors_mph.push_back(e.get<double>());
        sum += e.get<double>();
      }
      if (mb.contains("pitch") &&
          mb["pitch"].value("plate_error_in", nlohmann::json()).is_number()) {
        plate.push_back(mb["pitch"]["plate_error_in"].get<double>());
      }
    }
    m.fitted = static_cast<int>(m.release_speed_errors_mph.size());
    m.release_speed_rms_mph = Rms(m.release_speed_errors_mph);
    m.release_speed_mean_mph = m.fitted ? sum / m.fitted : NAN;
    m.plate_rms_in = Rms(plate);
    spdlog::info("place: layout {} measured on {} plays: release speed RMS {:.3f} mph ({} fitted)",
                 l + 1, count, m.release_speed_rms_mph, m.fitted);
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace lego
