// legotracker: the one command line of the testbench.
//   render  scene -> videos, truth, cameras      (sim)
//   track   videos (+ cameras) -> track.json     (tracker; also real footage)
//   score   truth + track -> scores.json         (eval)
//   run     all three on one scene
//   sample  scene with distributions -> N concrete scenes
//   overlay truth drawn over a rendered frame
//   stats   plays simulated without rendering -> spreads per pitch type
//   evaluate many plays' scores.json -> one table and summary JSON
//   bench   renderer fast path vs brute force, frames per second
//   set     scene sets and their render cache
//   regress a scene set scored against a committed baseline (exit 1: worse)
//   tune    tracker options searched on a scene set (grid, random, NLopt)
//   study   studies without rendering (study plane: the plane speed vs the 3D fit)
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>

#include "eval/cli/cli_common.h"
#include "eval/cli/verbs.h"
#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/signal_cleanup.h"

namespace {

// "unknown verb 'x'; did you mean ..." for a first argument that is neither an
// option nor a verb (CLI11 alone says "A subcommand is required").
bool RefuseUnknownVerb(const CLI::App& app, int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.empty() || arg[0] == '-') continue;
    std::vector<std::string> verbs;
    for (const CLI::App* sub : app.get_subcommands({})) verbs.push_back(sub->get_name());
    if (std::find(verbs.begin(), verbs.end(), arg) != verbs.end()) return false;
    std::string list;
    for (const auto& v : verbs) list += (list.empty() ? "" : ", ") + v;
    std::fprintf(stderr,
                 "legotracker: error: unknown verb '%s'%s; expected one of: %s (see --help)\n",
                 arg.c_str(), lego::DidYouMean(arg, verbs).c_str(), list.c_str());
    return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  // Before any thread: a stopping signal removes staging folders and
  // half-written files instead of leaving them.
  lego::InstallSignalCleanup();
  spdlog::set_default_logger(spdlog::stderr_color_st("legotracker"));
  spdlog::set_pattern("[%H:%M:%S.%e] %^%l%$ %v");

  CLI::App app{
      "legotracker: a testbench for video-based baseball tracking (the Legotracker paper).\n"
      "Renders synthetic plays with exact ground truth, tracks the ball with FMO-C + GBCV,\n"
      "estimates its speed from one camera (vertical-plane approximation) and from several\n"
      "calibrated blocks (PITCHf/x nine-parameter fit), and scores the result.\n"
      "Exit codes: 0 success, 2 bad input (file, option, argument), 1 a check failed\n"
      "(regress: a metric worse than its baseline) or an internal error."};
  app.require_subcommand(1);
  bool verbose = false;
  bool quiet = false;
  app.add_flag("-v,--verbose", verbose, "Log debug messages");
  app.add_flag("-q,--quiet", quiet, "Log warnings and errors only");

  std::map<CLI::App*, lego::cli::Action> actions;
  auto add = [&](auto adder) {
    const size_t before = app.get_subcommands({}).size();
    lego::cli::Action action = adder(app);
    actions[app.get_subcommands({})[before]] = std::move(action);
  };
  add(lego::cli::AddRenderVerb);
  add(lego::cli::AddTrackVerb);
  add(lego::cli::AddScoreVerb);
  add(lego::cli::AddRunVerb);
  add(lego::cli::AddSampleVerb);
  add(lego::cli::AddOverlayVerb);
  add(lego::cli::AddStatsVerb);
  add(lego::cli::AddEvaluateVerb);
  add(lego::cli::AddBenchVerb);
  add(lego::cli::AddSetVerb);
  add(lego::cli::AddRegressVerb);
  add(lego::cli::AddTuneVerb);
  add(lego::cli::AddAblateVerb);
  add(lego::cli::AddPlaceVerb);
  add(lego::cli::AddDetectionErrorsVerb);
  add(lego::cli::AddStudyVerb);

  if (RefuseUnknownVerb(app, argc, argv)) return 2;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  spdlog::set_level(verbose ? spdlog::level::debug
                            : (quiet ? spdlog::level::warn : spdlog::level::info));
  try {
    for (auto& [sub, action] : actions) {
      if (sub->parsed()) action();
    }
  } catch (const lego::InputError& e) {
    std::fprintf(stderr, "legotracker: error: %s\n", e.what());
    return 2;
  } catch (const lego::cli::GateFailed& e) {
    std::fprintf(stderr, "legotracker: %s\n", e.what());
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the user gave (or a folder under it) that cannot be made or written.
    std::fprintf(stderr, "legotracker: error: %s: %s\n", e.path1().c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "legotracker: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
