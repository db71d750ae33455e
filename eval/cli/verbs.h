#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace lego::cli {

// Each verb registers its subcommand and returns the action to run when it
// was chosen. Actions throw InputError for bad input (exit 2).
using Action = std::function<void()>;

Action AddRenderVerb(CLI::App& app);
Action AddTrackVerb(CLI::App& app);
Action AddScoreVerb(CLI::App& app);
Action AddRunVerb(CLI::App& app);
Action AddSampleVerb(CLI::App& app);
Action AddOverlayVerb(CLI::App& app);
Action AddStatsVerb(CLI::App& app);
Action AddEvaluateVerb(CLI::App& app);
Action AddBenchVerb(CLI::App& app);
Action AddSetVerb(CLI::App& app);
Action AddRegressVerb(CLI::App& app);
Action AddTuneVerb(CLI::App& app);
Action AddAblateVerb(CLI::App& app);
Action AddPlaceVerb(CLI::App& app);
Action AddDetectionErrorsVerb(CLI::App& app);
Action AddStudyVerb(CLI::App& app);

}  // namespace lego::cli
