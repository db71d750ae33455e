#include "tracker/core/output_stage.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string>

#include "tests/support/test_util.h"
#include "tracker/core/input_error.h"

namespace lego {
namespace {

using ::lego::testing::TempDir;
using ::lego::testing::WriteText;

namespace fs = std::filesystem;

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Every entry below `dir` (recursively, hidden ones included), relative to it.
std::set<std::string> Listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    names.insert(fs::relative(e.path(), dir).string());
  }
  return names;
}

TEST(OutputStage, CommitMovesFilesInPlaceAndRemovesStaging) {
  const TempDir tmp;
  const fs::path out = tmp.path() / "out";  // does not exist yet
  {
    OutputStage stage(out.string());
    WriteText(stage.Path("track.json"), "{\"a\": 1}\n");
    WriteText(stage.Path("sub/frames.txt"), "frame 0\nframe 1\n");
    EXPECT_EQ(stage.FinalPath("track.json"), (out / "track.json").string());
    // Staged files are not in place before the commit.
    EXPECT_FALSE(fs::exists(out / "track.json"));
    EXPECT_FALSE(fs::exists(out / "sub/frames.txt"));
    stage.Commit();
    EXPECT_EQ(ReadText(out / "track.json"), "{\"a\": 1}\n");
    EXPECT_EQ(ReadText(out / "sub/frames.txt"), "frame 0\nframe 1\n");
    // Nothing but the committed files (and the folder holding one) is left.
    EXPECT_EQ(Listing(out), (std::set<std::string>{"track.json", "sub", "sub/frames.txt"}));
  }
  // Destroying a committed stage does not touch the results.
  EXPECT_EQ(ReadText(out / "track.json"), "{\"a\": 1}\n");
  EXPECT_EQ(Listing(out), (std::set<std::string>{"track.json", "sub", "sub/frames.txt"}));
}

TEST(OutputStage, ExceptionBeforeCommitLeavesNoNewFiles) {
  const TempDir tmp;
  const fs::path out = tmp.path() / "out";
  fs::create_directories(out);
  WriteText((out / "previous.json").string(), "old run\n");
  WriteText((out / "track.json").string(), "older track\n");
  const std::set<std::string> before = Listing(out);
  try {
    OutputStage stage(out.string());
    WriteText(stage.Path("track.json"), "half-finished");
    WriteText(stage.Path("block.mp4"), "partial video");
    throw std::runtime_error("job failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(Listing(out), before);
  EXPECT_EQ(ReadText(out / "track.json"), "older track\n");
  EXPECT_EQ(ReadText(out / "previous.json"), "old run\n");
}

TEST(OutputStage, CommitReplacesAnOlderFileOfTheSameName) {
  const TempDir tmp;
  const fs::path out = tmp.path();
  WriteText((out / "scores.json").string(), "a much longer old score file\n");
  WriteText((out / "keep.txt").string(), "untouched\n");
  OutputStage stage(out.string());
  WriteText(stage.Path("scores.json"), "new\n");
  // Before the commit the old file is still what a reader sees.
  EXPECT_EQ(ReadText(out / "scores.json"), "a much longer old score file\n");
  stage.Commit();
  EXPECT_EQ(ReadText(out / "scores.json"), "new\n");
  EXPECT_EQ(ReadText(out / "keep.txt"), "untouched\n");
  EXPECT_EQ(Listing(out), (std::set<std::string>{"scores.json", "keep.txt"}));
}

TEST(OutputStage, PathRequestedButNeverWrittenIsSkipped) {
  const TempDir tmp;
  OutputStage stage(tmp.path().string());
  stage.Path("never_written.json");
  WriteText(stage.Path("written.json"), "x");
  stage.Commit();
  EXPECT_EQ(Listing(tmp.path()), (std::set<std::string>{"written.json"}));
}

TEST(PathInside, OnlyOrdinaryRelativeNamesResolveInsideTheFolder) {
  EXPECT_EQ(PathInside("/out", "cam.mp4"), fs::path("/out/cam.mp4"));
  EXPECT_EQ(PathInside("/out", "cam/frame_000001.png"), fs::path("/out/cam/frame_000001.png"));
  for (const std::string& bad :
       std::vector<std::string>{"", ".", "..", "../escape.mp4", "a/../../b", "/abs/x.mp4", "./x"}) {
    EXPECT_THROW(PathInside("/out", bad), InputError) << bad;
  }
}

TEST(FileSetStage, FilesAppearTogetherOnCommitAndNotAtAllWithout) {
  TempDir tmp;
  const fs::path a = tmp.path() / "track.json", b = tmp.path() / "sub" / "ovl.mp4";
  {
    FileSetStage stage;
    WriteText(stage.Path(a.string()), "a");
    WriteText(stage.Path(b.string()), "b");
    // Nothing under the final names before the commit; the temporaries keep
    // the extension (writers choose the format by it).
    EXPECT_FALSE(fs::exists(a));
    EXPECT_FALSE(fs::exists(b));
  }
  EXPECT_EQ(Listing(tmp.path()), (std::set<std::string>{"sub"}));
  {
    FileSetStage stage;
    const std::string temp = stage.Path(b.string());
    EXPECT_EQ(fs::path(temp).extension(), ".mp4");
    WriteText(stage.Path(a.string()), "a");
    WriteText(temp, "b");
    stage.Commit();
  }
  EXPECT_EQ(ReadText(a), "a");
  EXPECT_EQ(ReadText(b), "b");
  EXPECT_EQ(Listing(tmp.path()), (std::set<std::string>{"sub", "sub/ovl.mp4", "track.json"}));
  // A folder in the way or a file where a folder should be: InputError now.
  FileSetStage stage;
  EXPECT_THROW(stage.Path(tmp.path().string()), InputError);
  EXPECT_THROW(stage.Path((a / "x.json").string()), InputError);
}

}  // namespace
}  // namespace lego
