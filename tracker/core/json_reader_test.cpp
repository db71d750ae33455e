#include "tracker/core/json_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "tests/support/test_util.h"

namespace lego {
namespace {

using ::lego::testing::InputErrorText;
using ::lego::testing::TempDir;
using ::lego::testing::WriteText;

namespace fs = std::filesystem;
using ::testing::HasSubstr;

TEST(JsonReader, MissingFileNamesTheFile) {
  const TempDir dir;
  const std::string path = dir.File("does_not_exist.json");
  const std::string msg = InputErrorText([&] { ReadJsonFile(path); });
  EXPECT_THAT(msg, HasSubstr(path));
  EXPECT_THAT(msg, HasSubstr("cannot open"));
}

TEST(JsonReader, NanLiteralNamesLineColumnKeyAndExpectation) {
  const TempDir dir;
  const std::string path = dir.File("scene.json");
  // Line 3 is `  "fps": NaN,`: two spaces, "fps" (5 chars), ':' and a space
  // put the N at column 10.
  WriteText(path, "{\n  \"format\": \"x\",\n  \"fps\": NaN,\n  \"width_px\": 3\n}\n");
  const std::string msg = InputErrorText([&] { ReadJsonFile(path); });
  EXPECT_THAT(msg, HasSubstr(path + ":3:10"));
  EXPECT_THAT(msg, HasSubstr("\"fps\""));
  EXPECT_THAT(msg, HasSubstr("finite number"));
}

TEST(JsonReader, InfinityLiteralIsReportedAsNotFinite) {
  const TempDir dir;
  const std::string path = dir.File("inf.json");
  // `{"shutter_s": -Infinity}`: '{' is column 1, the quoted key ends at 12,
  // ':' 13, ' ' 14, '-' 15, so the parser trips on the I at column 16.
  WriteText(path, "{\"shutter_s\": -Infinity}");
  const std::string msg = InputErrorText([&] { ReadJsonFile(path); });
  EXPECT_THAT(msg, HasSubstr(path + ":1:16"));
  EXPECT_THAT(msg, HasSubstr("\"shutter_s\""));
  EXPECT_THAT(msg, HasSubstr("finite number"));
}

TEST(JsonReader, SyntaxErrorNamesTheLine) {
  const TempDir dir;
  const std::string path = dir.File("broken.json");
  // The stray comma closes line 2; the parser trips on the '}' of line 3.
  WriteText(path, "{\n  \"a\": 1,\n}\n");
  const std::string msg = InputErrorText([&] { ReadJsonFile(path); });
  EXPECT_THAT(msg, HasSubstr(path + ":3:1"));
  EXPECT_THAT(msg, HasSubstr("expected valid JSON"));
}

TEST(JsonReader, NumberBeyondDoubleRangeNamesTheFile) {
  const TempDir dir;
  const std::string path = dir.File("huge.json");
  // Valid JSON grammar, but larger than any double (max ~1.8e308).
  WriteText(path, "{\"fps\": 1e400}");
  const std::string msg = InputErrorText([&] { ReadJsonFile(path); });
  EXPECT_THAT(msg, HasSubstr(path));
  EXPECT_THAT(msg, HasSubstr("finite number"));
  EXPECT_THAT(msg, HasSubstr("at /fps"));
}

TEST(JsonReader, ErrorsNameTheJsonPointerOfTheBadValue) {
  const std::string msg =
      InputErrorText([&] { ParseJsonText(R"({"blocks": [{"a": 1}, {"fps": 1e999}]})", "s.json"); });
  EXPECT_THAT(msg, HasSubstr("s.json:"));
  EXPECT_THAT(msg, HasSubstr("at /blocks/1/fps"));
  // A key with '/' and '~' is escaped as JSON pointer says (RFC 6901).
  const std::string escaped =
      InputErrorText([&] { ParseJsonText(R"({"a/b~c": [1, 2, tru]})", "e.json"); });
  EXPECT_THAT(escaped, HasSubstr("at /a~1b~0c/2"));
}

TEST(JsonReader, NestingDeeperThanTheLimitIsRefusedWithoutRecursion) {
  // kMaxJsonDepth levels parse; one more is refused, and 10^6 levels (2 MB)
  // are refused as quickly, naming the limit.
  const std::string ok = std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']');
  EXPECT_NO_THROW(ParseJsonText(ok, "ok.json"));
  const std::string one_more = "[" + ok + "]";
  EXPECT_THAT(InputErrorText([&] { ParseJsonText(one_more, "deep.json"); }),
              HasSubstr("nested deeper than 256"));
  std::string huge;
  for (int i = 0; i < 1000000; ++i) huge += "{\"a\":";
  const std::string msg = InputErrorText([&] { ParseJsonText(huge, "huge.json"); });
  EXPECT_THAT(msg, HasSubstr("huge.json:"));
  EXPECT_THAT(msg, HasSubstr("/a/a/a"));
  EXPECT_THAT(msg, HasSubstr("expected at most 256"));
}

TEST(JsonReader, ADirectoryIsNotAJsonFile) {
  const TempDir dir;
  EXPECT_THAT(InputErrorText([&] { ReadJsonFile(dir.File("")); }), HasSubstr("is a directory"));
}

TEST(JsonView, UnknownKeysAreRefusedWithTheNearestKnownOne) {
  const nlohmann::json doc = nlohmann::json::parse(R"({"block": {"widht_px": 4, "fps": 30}})");
  const JsonView block = JsonView(doc, "in.json").Object("block");
  const std::string msg = InputErrorText([&] {
    block.RequireOnlyKeys({"width_px", "height_px", "fps"});
  });
  EXPECT_THAT(msg, HasSubstr("in.json:/block/widht_px"));
  EXPECT_THAT(msg, HasSubstr("unknown key"));
  EXPECT_THAT(msg, HasSubstr("did you mean \"width_px\""));
  EXPECT_NO_THROW(block.RequireOnlyKeys({"widht_px", "fps"}));
  // Nothing near: no suggestion, the known keys listed.
  const nlohmann::json far = nlohmann::json::parse(R"({"zzzzzzzz": 1})");
  const std::string msg2 = InputErrorText([&] {
    JsonView(far, "f.json").RequireOnlyKeys({"fps", "name"});
  });
  EXPECT_THAT(msg2, ::testing::Not(HasSubstr("did you mean")));
  EXPECT_THAT(msg2, HasSubstr("\"fps\", \"name\""));
}

TEST(EditDistance, HandWorkedExamples) {
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(EditDistance("widht_px", "width_px"), 1u);  // one swap
  EXPECT_EQ(EditDistance("fsp", "fps"), 1u);
  EXPECT_EQ(EditDistance("ca", "abc"), 3u);  // OSA, not full Damerau (2)
  EXPECT_EQ(EditDistance("", "abc"), 3u);
  EXPECT_EQ(EditDistance("fps", "fps"), 0u);
}

const nlohmann::json& Doc() {
  static const nlohmann::json doc = nlohmann::json::parse(R"({
    "format": "legotracker.scene/1",
    "block": {"name": "cam", "fps": "fast", "shutter_s": -0.002, "ok_s": 0.5,
              "position_m": [1, 2], "K": [[1, 0, 2], [0, 1], [0, 0, 1]],
              "K2": [[1, 0, 2], [0, 1, 3], [0, 0, "one"]], "K3": [[1, 0, 2], [0, 1, 3]]}
  })");
  return doc;
}

TEST(JsonView, MissingKeyNamesFilePathAndExpectation) {
  const JsonView root(Doc(), "in.json");
  const JsonView block = root.Object("block");
  EXPECT_EQ(block.path(), "/block");
  try {
    block.Double("width_px");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "in.json:/block/width_px");
    EXPECT_THAT(std::string(e.what()), HasSubstr("missing"));
    EXPECT_THAT(std::string(e.what()), HasSubstr("expected a finite number"));
  }
  const std::string msg = InputErrorText([&] { root.Object("pitch"); });
  EXPECT_THAT(msg, HasSubstr("in.json:/pitch"));
  EXPECT_THAT(msg, HasSubstr("expected an object"));
}

TEST(JsonView, WrongTypeNamesPathAndBothTypes) {
  const JsonView block = JsonView(Doc(), "in.json").Object("block");
  const std::string msg = InputErrorText([&] { block.Double("fps"); });
  EXPECT_THAT(msg, HasSubstr("in.json:/block/fps"));
  EXPECT_THAT(msg, HasSubstr("expected a finite number"));
  EXPECT_THAT(msg, HasSubstr("string"));
  // The other direction: a number where a string is wanted.
  const std::string msg2 = InputErrorText([&] { block.String("ok_s"); });
  EXPECT_THAT(msg2, HasSubstr("in.json:/block/ok_s"));
  EXPECT_THAT(msg2, HasSubstr("expected a string"));
}

TEST(JsonView, NegativeWherePositiveNamesPathAndBound) {
  const JsonView block = JsonView(Doc(), "in.json").Object("block");
  const std::string msg = InputErrorText([&] { block.PositiveDouble("shutter_s"); });
  EXPECT_THAT(msg, HasSubstr("in.json:/block/shutter_s"));
  EXPECT_THAT(msg, HasSubstr("expected a number > 0"));
  EXPECT_THAT(msg, HasSubstr("-0.002"));
  const std::string msg2 = InputErrorText([&] { block.NonNegativeDouble("shutter_s"); });
  EXPECT_THAT(msg2, HasSubstr("in.json:/block/shutter_s"));
  EXPECT_THAT(msg2, HasSubstr("expected a number >= 0"));
  // A valid value passes through unchanged; a default is used only when absent.
  EXPECT_EQ(block.PositiveDouble("ok_s"), 0.5);
  EXPECT_EQ(block.Double("absent_s", 7.25), 7.25);
  EXPECT_EQ(block.Double("ok_s", 7.25), 0.5);
}

TEST(JsonView, Vector3OfWrongLengthNamesPathAndLength) {
  const JsonView block = JsonView(Doc(), "in.json").Object("block");
  const std::string msg = InputErrorText([&] { block.Vector3("position_m"); });
  EXPECT_THAT(msg, HasSubstr("in.json:/block/position_m"));
  EXPECT_THAT(msg, HasSubstr("expected an array of 3 finite numbers"));
}

TEST(JsonView, MalformedMatrix3NamesTheBadRowOrEntry) {
  const JsonView block = JsonView(Doc(), "in.json").Object("block");
  // Row 1 has two entries.
  const std::string short_row = InputErrorText([&] { block.Matrix3("K"); });
  EXPECT_THAT(short_row, HasSubstr("in.json:/block/K/1"));
  EXPECT_THAT(short_row, HasSubstr("expected a row of 3 numbers"));
  // Entry (2, 2) is a string.
  const std::string bad_entry = InputErrorText([&] { block.Matrix3("K2"); });
  EXPECT_THAT(bad_entry, HasSubstr("in.json:/block/K2/2/2"));
  EXPECT_THAT(bad_entry, HasSubstr("expected a finite number"));
  // Only two rows.
  const std::string two_rows = InputErrorText([&] { block.Matrix3("K3"); });
  EXPECT_THAT(two_rows, HasSubstr("in.json:/block/K3"));
  EXPECT_THAT(two_rows, HasSubstr("expected a 3x3 matrix"));
}

TEST(JsonView, Matrix3ReadsRowsInOrder) {
  const nlohmann::json doc = {{"K", {{1.0, 2.0, 3.0}, {4.0, 5.0, 6.0}, {7.0, 8.0, 9.0}}}};
  const Eigen::Matrix3d m = JsonView(doc, "k.json").Matrix3("K");
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) EXPECT_EQ(m(r, c), 3 * r + c + 1) << r << "," << c;
  }
}

TEST(JsonView, RequireFormatMismatchNamesBothFormats) {
  const JsonView root(Doc(), "in.json");
  EXPECT_NO_THROW(root.RequireFormat("legotracker.scene/1"));
  const std::string msg = InputErrorText([&] { root.RequireFormat("legotracker.cameras/1"); });
  EXPECT_THAT(msg, HasSubstr("in.json:/format"));
  EXPECT_THAT(msg, HasSubstr("expected \"legotracker.cameras/1\""));
  EXPECT_THAT(msg, HasSubstr("\"legotracker.scene/1\""));
}

TEST(JsonView, ElementPathsIndexArrays) {
  const nlohmann::json doc = {{"blocks", {{{"fps", 60}}, {{"fps", -1}}}}};
  const JsonView blocks = JsonView(doc, "b.json").Array("blocks");
  EXPECT_EQ(blocks.Size(), 2u);
  EXPECT_EQ(blocks.Element(0).PositiveInt("fps"), 60);
  const std::string msg = InputErrorText([&] { blocks.Element(1).PositiveInt("fps"); });
  EXPECT_THAT(msg, HasSubstr("b.json:/blocks/1/fps"));
  EXPECT_THAT(msg, HasSubstr("expected an integer > 0"));
  const std::string out_of_range = InputErrorText([&] { blocks.Element(2); });
  EXPECT_THAT(out_of_range, HasSubstr("b.json:/blocks"));
}

TEST(JsonView, DoubleArrayTakesAnyLengthOfFiniteNumbers) {
  const nlohmann::json doc = {
      {"a", {0, 1.5, -2}}, {"e", nlohmann::json::array()}, {"s", {1, "x"}}, {"o", {{"k", 1}}}};
  const JsonView v(doc, "d.json");
  EXPECT_EQ(v.DoubleArray("a"), (std::vector<double>{0, 1.5, -2}));
  EXPECT_TRUE(v.DoubleArray("e").empty());
  EXPECT_THAT(InputErrorText([&] { v.DoubleArray("s"); }), HasSubstr("d.json:/s/1"));
  EXPECT_THAT(InputErrorText([&] { v.DoubleArray("o"); }), HasSubstr("d.json:/o"));
  EXPECT_THAT(InputErrorText([&] { v.DoubleArray("missing"); }), HasSubstr("d.json:/missing"));
}

TEST(JsonView, IntOutsideIntRangeIsRejectedNotWrapped) {
  const nlohmann::json doc = nlohmann::json::parse(
      R"({"max": 2147483647, "min": -2147483648, "w": 4294967297, "n": -3000000000})");
  const JsonView v(doc, "i.json");
  EXPECT_EQ(v.Int("max"), 2147483647);
  EXPECT_EQ(v.Int("min"), -2147483647 - 1);
  // 2^32 + 1 would wrap to 1, -3e9 to 1294967296.
  const std::string msg = InputErrorText([&] { v.Int("w"); });
  EXPECT_THAT(msg, HasSubstr("i.json:/w"));
  EXPECT_THAT(msg, HasSubstr("expected an integer in"));
  EXPECT_THAT(msg, HasSubstr("4294967297"));
  EXPECT_THAT(InputErrorText([&] { v.PositiveInt("w"); }), HasSubstr("i.json:/w"));
  EXPECT_THAT(InputErrorText([&] { v.Int("n", 5); }), HasSubstr("i.json:/n"));
}

TEST(WriteJsonFileAtomic, LeavesNoTempFileAndParsesBackEqual) {
  const TempDir dir;
  const std::string path = dir.File("nested/out.json");
  const nlohmann::json doc = {
      {"format", "legotracker.test/1"},
      {"tenth", 0.1},
      {"tiny", 1e-300},
      {"third", 1.0 / 3.0},
      {"big_int", 1234567890123LL},
      {"text", "caf\xc3\xa9 \"quoted\"\n"},
      {"list", {1, 2.5, false, nullptr, {{"k", "v"}}}},
  };
  WriteJsonFileAtomic(path, doc);
  EXPECT_EQ(ReadJsonFile(path), doc);
  // Overwrite with a different document: the new content replaces the old.
  nlohmann::json doc2 = doc;
  doc2["tenth"] = 0.2;
  WriteJsonFileAtomic(path, doc2, 4);
  EXPECT_EQ(ReadJsonFile(path), doc2);
  // Only the target is left in its folder.
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir.path() / "nested")) {
    names.push_back(entry.path().filename().string());
  }
  EXPECT_EQ(names, std::vector<std::string>{"out.json"});
}

TEST(WriteJsonFileAtomic, TextWriteRoundTripsBytes) {
  const TempDir dir;
  const std::string path = dir.File("raw.txt");
  const std::string text = std::string("line 1\nline 2\0binary", 20);
  WriteTextFileAtomic(path, text);
  std::ifstream in(path, std::ios::binary);
  const std::string back((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(back, text);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST(WriteJsonFileAtomic, FailedRenameThrowsInputErrorAndLeavesNoTempFile) {
  const TempDir dir;
  // The target name is taken by a directory: the rename cannot replace it.
  const std::string path = dir.File("taken.json");
  fs::create_directories(path);
  const std::string msg = InputErrorText([&] {
    WriteJsonFileAtomic(path, nlohmann::json{{"a", 1}});
  });
  EXPECT_THAT(msg, HasSubstr(path));
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    names.push_back(entry.path().filename().string());
  }
  EXPECT_EQ(names, std::vector<std::string>{"taken.json"});
  // A parent that is a regular file: also an InputError naming the path.
  WriteText(dir.File("plain_file"), "x");
  const std::string under_file = dir.File("plain_file/out.json");
  EXPECT_THAT(InputErrorText([&] { WriteJsonFileAtomic(under_file, nlohmann::json{}); }),
              HasSubstr(under_file));
}

}  // namespace
}  // namespace lego
