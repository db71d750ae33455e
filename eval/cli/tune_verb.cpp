#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>

#include "eval/cli/cli_common.h"
#include "eval/cli/verbs.h"
#include "eval/embedded_plot_tune.h"
#include "eval/regress/regression_gate.h"
#include "eval/sets/render_cache.h"
#include "eval/sets/scene_set.h"
#include "eval/sets/set_scoring.h"
#include "eval/tune/tune_search.h"
#include "eval/tune/tune_space.h"
#include "tracker/core/elapsed.h"
#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/output_stage.h"
#include "tracker/pipeline/tracker_profiles.h"

namespace lego::cli {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One evaluation of a set under an options overlay.
struct SetEvaluation {
  nlohmann::json overlay;
  double objective = kNaN;
  std::map<std::string, double> means;  // metric -> mean over the blocks that have it
  double per_frame_ms = kNaN;
};

double MeanOverBlocks(const std::vector<GateMetric>& metrics, const std::string& name) {
  double sum = 0;
  int n = 0;
  for (const GateMetric& m : metrics) {
    if (m.metric == name && std::isfinite(m.value)) {
      sum += m.value;
      ++n;
    }
  }
  return n ? sum / n : kNaN;
}

SetEvaluation EvaluateSet(const SceneSet& set, SetScoringOptions options,
                          const nlohmann::json& overlay, const std::string& where,
                          const TuneSpace& space) {
  options.overlays.push_back({overlay, where});
  const std::vector<ScoredPlay> plays = ScoreSceneSet(set, options);
  const std::vector<GateMetric> metrics = GateMetricsFromSummary(SummarizeScoredPlays(plays));
  SetEvaluation e;
  e.overlay = overlay;
  double time_sum = 0;
  int time_n = 0;
  for (const ScoredPlay& p : plays) {
    for (const auto& [block, t] : p.timings.items()) {
      // Tracking alone: decoding happens once, in the first trial.
      time_sum += t.value("track_per_frame_ms", 0.0);
      ++time_n;
    }
  }
  e.per_frame_ms = time_n ? time_sum / time_n : kNaN;
  for (const char* name : {"ball_precision", "ball_recall", "ball_f1"}) {
    e.means[name] = MeanOverBlocks(metrics, name);
  }
  e.objective = 0;
  for (const auto& [metric, weight] : space.objective) {
    const double v = metric == "per_frame_ms" ? e.per_frame_ms : MeanOverBlocks(metrics, metric);
    e.means[metric] = v;
    // A metric the set cannot measure (NaN) counts as its worst: 0 for a
    // weight > 0 share, no credit either way for an error.
    if (std::isfinite(v)) e.objective += weight * v;
  }
  return e;
}

// The unit-cube coordinates of the options' current defaults (clamped into
// each range): where NLopt starts.
std::vector<double> DefaultPoint(const TuneSpace& space, const SetScoringOptions& scoring) {
  const std::vector<TrackerOptionsOverlay>& base = scoring.overlays;
  TrackerOptions start;
  if (scoring.profile) start = TrackerProfileOptions(*scoring.profile, "--tracker-profile");
  for (const TrackerOptionsOverlay& o : base) start = TrackerOptionsFromJson(o.doc, o.where, start);
  const nlohmann::json defaults = TrackerOptionsToJson(start);
  std::vector<double> point;
  for (const TuneParameter& p : space.parameters) {
    const nlohmann::json& v = defaults.at(p.Section()).at(p.Key());
    double u = 0.5;
    if (p.type == TuneParameter::Type::kChoice) {
      for (size_t i = 0; i < p.values.size(); ++i) {
        if (p.values[i] == v) u = (i + 0.5) / static_cast<double>(p.values.size());
      }
    } else if (v.is_number()) {
      const double x = std::clamp(v.get<double>(), p.min, p.max);
      u = p.log_scale ? (std::log(x) - std::log(p.min)) / (std::log(p.max) - std::log(p.min))
                      : (x - p.min) / (p.max - p.min);
    }
    point.push_back(u);
  }
  return point;
}

// Trials that no other trial beats on recall, precision and time together.
std::vector<int> ParetoFront(const std::vector<SetEvaluation>& e) {
  auto better_or_equal = [](const SetEvaluation& a, const SetEvaluation& b) {
    return a.means.at("ball_recall") >= b.means.at("ball_recall") &&
           a.means.at("ball_precision") >= b.means.at("ball_precision") &&
           a.per_frame_ms <= b.per_frame_ms;
  };
  auto strictly = [](const SetEvaluation& a, const SetEvaluation& b) {
    return a.means.at("ball_recall") > b.means.at("ball_recall") ||
           a.means.at("ball_precision") > b.means.at("ball_precision") ||
           a.per_frame_ms < b.per_frame_ms;
  };
  std::vector<int> front;
  for (size_t i = 0; i < e.size(); ++i) {
    bool dominated = false;
    for (size_t j = 0; j < e.size() && !dominated; ++j) {
      dominated = j != i && better_or_equal(e[j], e[i]) && strictly(e[j], e[i]);
    }
    if (!dominated) front.push_back(static_cast<int>(i));
  }
  return front;
}

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

nlohmann::json EvaluationJson(const SetEvaluation& e) {
  nlohmann::json means = nlohmann::json::object();
  for (const auto& [k, v] : e.means) means[k] = Num(v);
  return {{"options", e.overlay},
          {"objective", Num(e.objective)},
          {"metrics", means},
          {"per_frame_ms", Num(e.per_frame_ms)}};
}

// What a tune run needs besides the search: the sets and how to score them.
struct TuneInputs {
  TuneSpace space;
  SceneSet set;
  std::optional<SceneSet> validation;
  SetScoringOptions scoring;
  std::string space_file, set_file, validation_file;
};

// The trials of a search: each evaluation in order (identical option sets
// are tracked once), with its point, and the search's wall time.
struct TuneRun {
  std::vector<SetEvaluation> evaluations;
  std::vector<TuneTrial> trials;
  size_t distinct = 0;
  double minutes = 0;
  int best = 0;
};

TuneRun RunTrials(const TuneInputs& in, TuneMethod method, int max_trials, uint64_t seed) {
  TuneRun run;
  const auto t0 = std::chrono::steady_clock::now();
  auto minutes = [&] { return SecondsSince(t0) / 60; };
  std::map<std::string, SetEvaluation> memo;
  auto evaluate = [&](const std::vector<double>& point) {
    const nlohmann::json overlay = in.space.OverlayAt(point);
    const std::string key = overlay.dump();
    auto it = memo.find(key);
    if (it == memo.end()) {
      const std::string where = fmt::format("{} (trial {})", in.space_file, run.evaluations.size());
      it = memo.emplace(key, EvaluateSet(in.set, in.scoring, overlay, where, in.space)).first;
    }
    run.evaluations.push_back(it->second);
    spdlog::info("tune: trial {} objective {:.4f} (ball F1 {:.4f}) {}; {:.2f} trials/min",
                 run.evaluations.size() - 1, it->second.objective, it->second.means["ball_f1"], key,
                 run.evaluations.size() / std::max(minutes(), 1e-9));
    return it->second.objective;
  };
  run.trials = RunTuneSearch(in.space, method, max_trials, seed, DefaultPoint(in.space, in.scoring),
                             evaluate);
  run.minutes = minutes();
  run.distinct = memo.size();
  for (size_t i = 1; i < run.trials.size(); ++i) {
    if (run.trials[i].objective > run.trials[run.best].objective) run.best = static_cast<int>(i);
  }
  return run;
}

// trials.jsonl and trials.csv, one line per trial.
void WriteTrialTables(const TuneSpace& space, const TuneRun& run, FileSetStage& stage,
                      const std::filesystem::path& dir) {
  std::ofstream jsonl(stage.Path((dir / "trials.jsonl").string()));
  std::ofstream csv(stage.Path((dir / "trials.csv").string()));
  csv << "index,objective,ball_precision,ball_recall,ball_f1,per_frame_ms";
  for (const TuneParameter& p : space.parameters) csv << "," << p.option;
  csv << "\n";
  for (size_t i = 0; i < run.evaluations.size(); ++i) {
    const SetEvaluation& e = run.evaluations[i];
    nlohmann::json line = EvaluationJson(e);
    line["index"] = i;
    line["point"] = run.trials[i].point;
    jsonl << line.dump() << "\n";
    csv << fmt::format("{},{},{},{},{},{}", i, e.objective, e.means.at("ball_precision"),
                       e.means.at("ball_recall"), e.means.at("ball_f1"), e.per_frame_ms);
    for (const TuneParameter& p : space.parameters) {
      csv << "," << e.overlay.at(p.Section()).at(p.Key()).dump();
    }
    csv << "\n";
  }
}

// The defaults and the best options scored on the validation set.
nlohmann::json ValidationReport(const TuneInputs& in, const SetEvaluation& best,
                                const std::string& best_file) {
  spdlog::info("tune: scoring the defaults and the best options on {}", in.validation_file);
  const SetEvaluation before =
      EvaluateSet(*in.validation, in.scoring, nlohmann::json::object(), "defaults", in.space);
  const SetEvaluation after =
      EvaluateSet(*in.validation, in.scoring, best.overlay, best_file, in.space);
  std::printf("validation %s: objective %.4f -> %.4f, ball F1 %.4f -> %.4f\n",
              in.validation_file.c_str(), before.objective, after.objective,
              before.means.at("ball_f1"), after.means.at("ball_f1"));
  return {{"set", in.validation_file},
          {"defaults", EvaluationJson(before)},
          {"best", EvaluationJson(after)}};
}

// Every output but the plot, staged and moved into place together.
void WriteTuneOutputs(const TuneInputs& in, const std::string& method, const TuneRun& run,
                      const std::filesystem::path& dir) {
  FileSetStage stage;
  WriteTrialTables(in.space, run, stage, dir);
  nlohmann::json front = nlohmann::json::array();
  for (int i : ParetoFront(run.evaluations)) {
    nlohmann::json t = EvaluationJson(run.evaluations[i]);
    t["index"] = i;
    front.push_back(t);
  }
  WriteJsonFileAtomic(
      stage.Path((dir / "pareto.json").string()),
      {{"format", "legotracker.tune_pareto/1"},
       {"axes", {"ball_recall (max)", "ball_precision (max)", "per_frame_ms (min)"}},
       {"best_index", run.best},
       {"front", front}});
  const SetEvaluation& best = run.evaluations[run.best];
  // The starting options (--tracker-options) with the best trial over them:
  // the one file that reproduces the trial.
  nlohmann::json best_options = nlohmann::json::object();
  for (const TrackerOptionsOverlay& o : in.scoring.overlays) best_options.merge_patch(o.doc);
  best_options.merge_patch(best.overlay);
  best_options["format"] = "legotracker.tracker_options/1";
  if (in.scoring.profile) best_options["profile"] = *in.scoring.profile;
  const std::string best_file = (dir / "best_options.json").string();
  WriteJsonFileAtomic(stage.Path(best_file), best_options);
  nlohmann::json summary = {
      {"format", "legotracker.tune_summary/1"},
      {"set", in.set_file},
      {"space", in.space_file},
      {"method", method},
      {"trials", run.evaluations.size()},
      {"distinct_trials", run.distinct},
      {"minutes", run.minutes},
      {"trials_per_minute", run.evaluations.size() / std::max(run.minutes, 1e-9)},
      {"best", EvaluationJson(best)}};
  if (in.validation) summary["validation"] = ValidationReport(in, best, best_file);
  WriteJsonFileAtomic(stage.Path((dir / "summary.json").string()), summary);
  stage.Commit();
}

// pareto.png by matplotlib through the compiled-in script; a warning only.
void DrawPareto(const std::filesystem::path& dir) {
  const std::string script = (dir / "plot_tune.py").string();
  std::ofstream(script) << kEmbeddedPlotTuneScript;
  // Debian's interpreter first: python3-matplotlib is installed for it, and
  // a python3 earlier on PATH (pyenv, a venv) may lack it.
  const std::string python =
      std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string command = python + " '" + script + "' '" + dir.string() + "' 2>&1";
  if (std::system(command.c_str()) != 0) {
    spdlog::warn("tune: no pareto.png (needs python3-matplotlib; `{} {} {}` draws it)", python,
                 script, dir.string());
  }
}

}  // namespace

Action AddTuneVerb(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "tune",
      "Tune tracker options on a scene set: the space file names options with ranges (real,\n"
      "int, linear or log; or choices) and a weighted objective over `regress` metrics\n"
      "(averaged over blocks) and per_frame_ms; maximised by grid, seeded random or NLopt\n"
      "BOBYQA from the defaults (with --tracker-options over them: e.g.\n"
      "{\"view_defaults\": {\"enabled\": false}} starts from the paper's thresholds). Renders\n"
      "each play once (the cache) and decodes it once; every trial tracks and scores the whole\n"
      "set, its plays in parallel. With --validation the defaults and the best trial are scored "
      "on\n"
      "a second set too, so overfitting shows. Writes best_options.json, trials.jsonl,\n"
      "trials.csv, pareto.json, pareto.png and summary.json into --out.");
  auto set_file = std::make_shared<std::string>();
  auto space_file = std::make_shared<std::string>();
  auto method_name = std::make_shared<std::string>("random");
  auto trials = std::make_shared<int>(20);
  auto seed = std::make_shared<int64_t>(1);
  auto validation_file = std::make_shared<std::string>();
  auto cache = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto common = std::make_shared<CommonOptions>();
  cmd->add_option("set", *set_file, "Training scene set (legotracker.scene_set/1)")->required();
  cmd->add_option("--space", *space_file, "Search space (legotracker.tune_space/1)")->required();
  cmd->add_option("--method", *method_name, "grid, random or nlopt")->capture_default_str();
  cmd->add_option("--trials", *trials, "Most trials (grid: the first this many points)")
      ->capture_default_str();
  cmd->add_option("--seed", *seed, "Seed of the random method's points")->capture_default_str();
  cmd->add_option("--validation", *validation_file, "Scene set to report the result on");
  auto options_file = std::make_shared<std::string>();
  cmd->add_option("--tracker-options", *options_file,
                  "Tracker options JSON under every trial's and the validation defaults' (the "
                  "starting point)");
  auto profile = std::make_shared<std::string>();
  AddTrackerProfileOption(*cmd, *profile);
  cmd->add_option("--cache", *cache, "Render cache folder (default: see `set --help`)");
  cmd->add_option("-o,--out", *out, "Output folder")->required();
  AddCommonOptions(*cmd, *common);
  return [=] {
    ApplyThreadLimit(common->threads);
    const TuneMethod method = TuneMethodFromName(*method_name);
    if (*seed < 0) throw InputError("--seed", "expected an integer >= 0");
    TuneInputs in;
    in.space_file = *space_file;
    in.set_file = *set_file;
    in.validation_file = *validation_file;
    in.space = ReadTuneSpace(*space_file);
    in.set = LoadSceneSet(*set_file);
    if (!validation_file->empty()) in.validation = LoadSceneSet(*validation_file);
    in.scoring.cache_dir = RenderCacheDir(*cache);
    in.scoring.threads = common->threads;
    in.scoring.overlays = LoadTrackerOptions({}, "", *options_file, *profile).overlays;
    if (!profile->empty()) in.scoring.profile = *profile;
    // Render once, decode once, track many: every trial after the first
    // reads the frames kept here.
    DecodedVideoCache decoded;
    in.scoring.decoded_videos = &decoded;
    std::filesystem::create_directories(*out);

    const TuneRun run = RunTrials(in, method, *trials, static_cast<uint64_t>(*seed));
    WriteTuneOutputs(in, *method_name, run, *out);
    DrawPareto(*out);
    const SetEvaluation& best = run.evaluations[run.best];
    std::printf(
        "tune: %zu trials (%zu distinct) in %.1f min, %.2f trials/min; best objective %.4f "
        "(ball F1 %.4f) at trial %d\nwrote %s/best_options.json, trials.jsonl, trials.csv, "
        "pareto.json, pareto.png, summary.json\n",
        run.evaluations.size(), run.distinct, run.minutes,
        run.evaluations.size() / std::max(run.minutes, 1e-9), best.objective,
        best.means.at("ball_f1"), run.best, out->c_str());
  };
}

}  // namespace lego::cli
