// libFuzzer target: scores.json as `legotracker evaluate` reads it
// (eval/scoring/score_summary.h): ReadJsonFile, SummarizeScores over the file given
// twice (two plays), the summary's JSON and its table.
#include "eval/scoring/score_summary.h"
#include "tests/fuzz/fuzz_util.h"
#include "tracker/core/json_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lego;
  const std::string path = fuzz::WriteInput(data, size, "scores.json");
  fuzz::ExpectOnlyInputError("SummarizeScores", [&] {
    const std::vector<std::string> files = FindScoreFiles({path});
    const nlohmann::json doc = ReadJsonFile(files.at(0));
    const ScoreSummary summary =
        SummarizeScores({doc, doc}, {path, path}, DefaultEventTolerances());
    summary.ToJson().dump();
    FormatScoreSummary(summary);
  });
  return 0;
}
