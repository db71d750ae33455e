#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tracker/core/input_error.h"

namespace lego {

// The deepest nesting of arrays and objects any JSON input may have. Deeper
// documents are refused while parsing, before they are built (a 200 KB file
// of brackets would otherwise exhaust the stack of any recursive consumer).
constexpr size_t kMaxJsonDepth = 256;

// Parses JSON text read from `file` (a name for messages). Errors are
// InputError naming the file, the JSON pointer of the value being parsed, the
// line:column, and what was expected: a syntax error, NaN/Infinity, a number
// no double holds (1e400), nesting deeper than kMaxJsonDepth.
nlohmann::json ParseJsonText(const std::string& text, const std::string& file);

// Throws InputError naming `file` when `doc` (built in memory, not read by
// ParseJsonText) nests deeper than kMaxJsonDepth; iterative, so any depth is
// safe to check. For readers that take an already parsed document.
void RequireJsonDepthWithinLimit(const nlohmann::json& doc, const std::string& file);

// Parses a JSON file (ParseJsonText); a directory or unreadable path is an
// InputError too. Throws InputError naming the file (and line:column, and
// the key in front of the error) when it cannot be read or is not JSON; NaN and
// Infinity literals are reported as such since JSON has no such numbers.
nlohmann::json ReadJsonFile(const std::string& path);

// Writes `doc` to `path` atomically: to a temporary name beside it, then
// renamed, so a reader never sees a half-written file.
void WriteJsonFileAtomic(const std::string& path, const nlohmann::json& doc, int indent = 1);

// Writes bytes atomically (temporary file + rename).
void WriteTextFileAtomic(const std::string& path, const std::string& text);

// Edit distance counting insertions, deletions, substitutions and swaps of
// two neighbouring letters (optimal string alignment), for "did you mean"
// suggestions: a typing slip like "widht" is one edit from "width".
size_t EditDistance(const std::string& a, const std::string& b);

// `got` and the entry of `known` nearest to it, as " (did you mean \"x\"?)"
// when that is at most a third of the longer name away, else "".
std::string DidYouMean(const std::string& got, const std::vector<std::string>& known);

// A read-only view of one JSON value that knows where it sits (file and JSON
// pointer path), so every error names both and says what was expected.
class JsonView {
 public:
  JsonView(const nlohmann::json& value, std::string file, std::string path = "")
      : value_(&value), file_(std::move(file)), path_(std::move(path)) {}

  const nlohmann::json& value() const { return *value_; }
  const std::string& file() const { return file_; }
  // JSON pointer of this value, "" for the root.
  const std::string& path() const { return path_; }
  // "file:/json/path", for messages.
  std::string Where(const std::string& key = "") const;

  bool Has(const std::string& key) const;
  // Required members; throw when missing or of the wrong type.
  JsonView Object(const std::string& key) const;
  JsonView Array(const std::string& key) const;
  JsonView Element(size_t index) const;
  size_t Size() const;

  double Double(const std::string& key) const;  // finite number
  double Double(const std::string& key, double default_value) const;
  // NaN when the key is absent or null (how our writers store an unknown
  // number), else a finite number.
  double DoubleOrNaN(const std::string& key) const;
  double PositiveDouble(const std::string& key) const;  // finite and > 0
  double NonNegativeDouble(const std::string& key) const;
  double NonNegativeDouble(const std::string& key, double default_value) const;
  int Int(const std::string& key) const;
  int Int(const std::string& key, int default_value) const;
  int PositiveInt(const std::string& key) const;
  bool Bool(const std::string& key, bool default_value) const;
  std::string String(const std::string& key) const;
  std::string String(const std::string& key, const std::string& default_value) const;
  // Array of exactly N finite numbers.
  Eigen::Vector3d Vector3(const std::string& key) const;
  std::vector<double> Doubles(const std::string& key, size_t expected_size) const;
  // Array of any number of finite numbers (possibly none).
  std::vector<double> DoubleArray(const std::string& key) const;
  // A 3x3 matrix written as three rows of three finite numbers.
  Eigen::Matrix3d Matrix3(const std::string& key) const;

  // Refuses a member whose key is not in `known` (an object only), naming
  // it, the known keys, and the nearest one when it is a likely misspelling
  // ("did you mean ...").
  void RequireOnlyKeys(const std::vector<std::string>& known) const;

  // Checks "format" equals `expected_format` (e.g. "legotracker.scene/1").
  void RequireFormat(const std::string& expected_format) const;

  [[noreturn]] void Fail(const std::string& key, const std::string& expected) const;

 private:
  const nlohmann::json& Member(const std::string& key, const char* expected) const;
  std::string ChildPath(const std::string& key) const { return path_ + "/" + key; }

  const nlohmann::json* value_;
  std::string file_;
  std::string path_;
};

}  // namespace lego
