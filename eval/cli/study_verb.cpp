#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "eval/cli/cli_common.h"
#include "eval/cli/verbs.h"
#include "eval/embedded_plot_plane_study.h"
#include "eval/study/plane_study.h"
#include "eval/study/plane_study_spec.h"
#include "sim/scene/scene.h"
#include "tracker/core/elapsed.h"
#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/output_stage.h"

namespace lego::cli {

namespace {

// plane_study.png by matplotlib through the compiled-in script; a warning only.
void DrawPlaneStudy(const std::filesystem::path& dir) {
  const std::string script = (dir / "plot_plane_study.py").string();
  std::ofstream(script) << kEmbeddedPlotPlaneStudyScript;
  // Debian's interpreter first: python3-matplotlib is installed for it.
  const std::string python =
      std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string command = python + " '" + script + "' '" + dir.string() + "' 2>&1";
  if (std::system(command.c_str()) != 0) {
    spdlog::warn(
        "study plane: no plane_study.png (needs python3 with matplotlib; `{} {} {}` draws it)",
        python, script, dir.string());
  }
}

void RunStudyPlane(const std::string& spec_file, int plays, int64_t seed, const std::string& out) {
  const std::string spec_name = spec_file.empty() ? "<built-in plane study spec>" : spec_file;
  const nlohmann::json spec_doc = spec_file.empty()
                                      ? ParseJsonText(DefaultPlaneStudySpecText(), spec_name)
                                      : ReadJsonFile(spec_file);
  PlaneStudyOptions options = ParsePlaneStudySpec(spec_doc, spec_name);
  if (plays != 0) {
    if (plays < 0) throw InputError("--plays", "expected a count >= 1");
    options.plays = plays;
  }
  if (seed >= 0) options.seed = static_cast<uint64_t>(seed);
  options.Check();
  const std::string family_name =
      options.scene_file.empty() ? "<embedded default.json>" : options.scene_file;
  const nlohmann::json family = WithPitcherHand(
      options.scene_file.empty() ? ParseJsonText(EmbeddedDefaultSceneText(), family_name)
                                 : ReadJsonFile(options.scene_file),
      options.pitcher_hand, family_name);
  // Bad output folders fail before the work.
  OutputStage stage(out);
  const auto t0 = std::chrono::steady_clock::now();
  spdlog::info("study plane: sampling {} plays of {} (seed {})", options.plays, family_name,
               options.seed);
  const std::vector<StudyPitch> pitches =
      SampleStudyPitches(family, family_name, options.plays, options.seed);
  spdlog::info("study plane: {} configurations x 2 sides x {} plays", options.configs.size(),
               pitches.size());
  const PlaneStudyResult result = RunPlaneStudy(pitches, options);
  nlohmann::json study = PlaneStudyJson(result, pitches, options);
  study["spec"] = spec_name;
  study["seconds"] = SecondsSince(t0);
  WriteJsonFileAtomic(stage.Path("study.json"), study);
  WriteTextFileAtomic(stage.Path("plane_study.csv"), PlaneStudyCsv(result, pitches));
  WriteJsonFileAtomic(stage.Path("spec.json"), spec_doc);
  stage.Commit();
  std::printf("%s", PlaneStudyTable(result).c_str());
  std::fflush(stdout);
  DrawPlaneStudy(out);
  std::printf("wrote %s/study.json, plane_study.csv, spec.json, plane_study.png\n", out.c_str());
}

}  // namespace

Action AddStudyVerb(CLI::App& app) {
  auto* cmd = app.add_subcommand("study", "Studies of the tracker's methods without rendering");
  cmd->require_subcommand(1);
  auto* plane = cmd->add_subcommand(
      "plane",
      "The paper's single-camera vertical-plane speed against the truth and the multi-block\n"
      "fit, per camera side (third / first base), height, distance and frame rate (issue 18).\n"
      "Samples plays of a scene family, projects the true ball at each frame's mid-exposure\n"
      "time (with seeded pixel noise), runs EstimatePlaneSpeed per camera and FitPitchFx of a\n"
      "configuration's two mirrored cameras, and finds per side the plane_offset_m that zeroes\n"
      "the mean plane error. Writes study.json (legotracker.plane_study/1), plane_study.csv,\n"
      "spec.json and plane_study.png into --out and prints the table.");
  auto spec = std::make_shared<std::string>();
  auto plays = std::make_shared<int>(0);
  auto seed = std::make_shared<int64_t>(-1);
  auto out = std::make_shared<std::string>("plane_study");
  auto common = std::make_shared<CommonOptions>();
  plane->add_option("--spec", *spec,
                    "Study spec (legotracker.plane_study_spec/1; default: the built-in one, "
                    "docs/plane_study.md)");
  plane->add_option("--plays", *plays, "Plays to sample (default: the spec's)");
  plane->add_option("--seed", *seed, "Seed of the plays and the pixel noise (default: the spec's)");
  plane->add_option("-o,--out", *out, "Output folder")->capture_default_str();
  AddCommonOptions(*plane, *common);
  return [=] {
    ApplyThreadLimit(common->threads);
    if (plane->parsed()) RunStudyPlane(*spec, *plays, *seed, *out);
  };
}

}  // namespace lego::cli
