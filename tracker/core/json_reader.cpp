#include "tracker/core/json_reader.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "tracker/core/signal_cleanup.h"

namespace lego {
namespace {

const char* TypeName(const nlohmann::json& j) { return j.type_name(); }

// Finds line and column of a byte offset, and the last "key": before it.
std::string DescribePosition(const std::string& text, size_t offset) {
  offset = std::min(offset, text.size());
  int line = 1, column = 1;
  for (size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  std::string where = fmt::format("{}:{}", line, column);
  const size_t colon = text.rfind(':', offset > 0 ? offset - 1 : 0);
  if (colon != std::string::npos) {
    const size_t close = text.rfind('"', colon);
    if (close != std::string::npos && close > 0) {
      const size_t open = text.rfind('"', close - 1);
      if (open != std::string::npos) {
        where += " (after key \"" + text.substr(open + 1, close - open - 1) + "\")";
      }
    }
  }
  return where;
}

// Builds the document like nlohmann's DOM parser, and keeps the JSON pointer
// of the value being parsed so that an error (a syntax error, a number no
// double holds, nesting past kMaxJsonDepth) names where it is. The depth is
// checked when a container opens, before anything below it is allocated.
class PathTrackingSax {
 public:
  PathTrackingSax(nlohmann::json& root, const std::string& file, const std::string& text)
      : dom_(root, true), file_(file), text_(text) {}

  bool null() { return Value() && dom_.null(); }
  bool boolean(bool v) { return Value() && dom_.boolean(v); }
  bool number_integer(nlohmann::json::number_integer_t v) {
    return Value() && dom_.number_integer(v);
  }
  bool number_unsigned(nlohmann::json::number_unsigned_t v) {
    return Value() && dom_.number_unsigned(v);
  }
  bool number_float(nlohmann::json::number_float_t v, const std::string& s) {
    return Value() && dom_.number_float(v, s);
  }
  bool string(std::string& v) { return Value() && dom_.string(v); }
  bool binary(nlohmann::json::binary_t& v) { return Value() && dom_.binary(v); }
  bool start_object(std::size_t n) {
    Value();
    Open(false);
    return dom_.start_object(n);
  }
  bool key(std::string& k) {
    stack_.back().key = k;
    return dom_.key(k);
  }
  bool end_object() {
    stack_.pop_back();
    return dom_.end_object();
  }
  bool start_array(std::size_t n) {
    Value();
    Open(true);
    return dom_.start_array(n);
  }
  bool end_array() {
    stack_.pop_back();
    return dom_.end_array();
  }
  bool parse_error(std::size_t position, const std::string& token,
                   const nlohmann::json::exception& e) {
    const size_t offset = position > 0 ? position - 1 : 0;
    std::string expected = "expected valid JSON";
    if (e.id == 406) {
      expected = "number out of range; expected a finite number";
    } else {
      for (const char* bad : {"NaN", "nan", "Infinity", "-Infinity", "inf"}) {
        if (token.rfind(bad, 0) == 0 ||
            text_.compare(std::min(offset, text_.size()), std::strlen(bad), bad) == 0) {
          expected = "NaN/Infinity is not a JSON number; expected a finite number";
        }
      }
    }
    // A value that fails to parse never reaches the handler: in an array the
    // failing one is the element after the last complete one.
    if (!stack_.empty() && stack_.back().array) ++stack_.back().index;
    throw InputError(file_ + ":" + DescribePosition(text_, offset) + " at " + Pointer(),
                     expected + " (" + e.what() + ")");
  }

 private:
  struct Level {
    bool array = false;
    long index = -1;  // of the element being parsed, in an array
    std::string key;  // of the member being parsed, in an object
  };

  // A value starts: in an array it is the next element.
  bool Value() {
    if (!stack_.empty() && stack_.back().array) ++stack_.back().index;
    return true;
  }

  void Open(bool array) {
    if (stack_.size() >= kMaxJsonDepth) {
      throw InputError(file_ + ":" + Pointer(),
                       fmt::format("nested deeper than {0} levels; expected at most {0} nested "
                                   "arrays and objects",
                                   kMaxJsonDepth));
    }
    stack_.push_back({array, -1, {}});
  }

  std::string Pointer() const {
    std::string p;
    for (const Level& l : stack_) {
      if (l.array) {
        if (l.index >= 0) p += fmt::format("/{}", l.index);
      } else if (!l.key.empty()) {
        std::string k;
        for (char c : l.key) k += c == '~' ? "~0" : (c == '/' ? "~1" : std::string(1, c));
        p += "/" + k;
      }
    }
    return p.empty() ? "/" : p;
  }

  nlohmann::detail::json_sax_dom_parser<nlohmann::json> dom_;
  const std::string& file_;
  const std::string& text_;
  std::vector<Level> stack_;
};

}  // namespace

nlohmann::json ParseJsonText(const std::string& text, const std::string& file) {
  nlohmann::json doc;
  PathTrackingSax sax(doc, file, text);
  nlohmann::json::sax_parse(text, &sax);
  return doc;
}

void RequireJsonDepthWithinLimit(const nlohmann::json& doc, const std::string& file) {
  std::vector<std::pair<const nlohmann::json*, size_t>> pending{{&doc, 1}};
  while (!pending.empty()) {
    const auto [value, depth] = pending.back();
    pending.pop_back();
    if (!value->is_structured()) continue;
    if (depth > kMaxJsonDepth) {
      throw InputError(file, fmt::format("nested deeper than {0} levels; expected at most {0} "
                                         "nested arrays and objects",
                                         kMaxJsonDepth));
    }
    for (const auto& child : *value) pending.push_back({&child, depth + 1});
  }
}

nlohmann::json ReadJsonFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path, "is a directory; expected a JSON file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open file; expected a readable JSON file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return ParseJsonText(buffer.str(), path);
}

void WriteTextFileAtomic(const std::string& path, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  // A failure here shows up as the open failure below, with the path.
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  const fs::path temp = fmt::format("{}.tmp{}", target.string(), ::getpid());
  const SignalCleanupRegistration cleanup(temp.string());
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path, "cannot write file; expected a writable location");
    out << text;
    out.flush();
    if (!out) {
      fs::remove(temp);
      throw InputError(path, "write failed (disk full?)");
    }
  }
  fs::rename(temp, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw InputError(
        path, "cannot replace the file (" + ec.message() + "); expected a writable file path");
  }
}

void WriteJsonFileAtomic(const std::string& path, const nlohmann::json& doc, int indent) {
  WriteTextFileAtomic(path, doc.dump(indent) + "\n");
}

std::string JsonView::Where(const std::string& key) const {
  const std::string p = key.empty() ? path_ : ChildPath(key);
  return file_ + ":" + (p.empty() ? "/" : p);
}

void JsonView::Fail(const std::string& key, const std::string& expected) const {
  throw InputError(Where(key), expected);
}

bool JsonView::Has(const std::string& key) const {
  return value_->is_object() && value_->contains(key);
}

const nlohmann::json& JsonView::Member(const std::string& key, const char* expected) const {
  if (!value_->is_object()) {
    throw InputError(Where(), std::string("expected an object, got ") + TypeName(*value_));
  }
  auto it = value_->find(key);
  if (it == value_->end()) Fail(key, std::string("missing; expected ") + expected);
  return *it;
}

JsonView JsonView::Object(const std::string& key) const {
  const auto& j = Member(key, "an object");
  if (!j.is_object()) Fail(key, std::string("expected an object, got ") + TypeName(j));
  return JsonView(j, file_, ChildPath(key));
}

JsonView JsonView::Array(const std::string& key) const {
  const auto& j = Member(key, "an array");
  if (!j.is_array()) Fail(key, std::string("expected an array, got ") + TypeName(j));
  return JsonView(j, file_, ChildPath(key));
}

JsonView JsonView::Element(size_t index) const {
  if (!value_->is_array() || index >= value_->size()) {
    throw InputError(Where(), fmt::format("expected an array with an element {}", index));
  }
  return JsonView((*value_)[index], file_, fmt::format("{}/{}", path_, index));
}

size_t JsonView::Size() const { return value_->size(); }

double JsonView::Double(const std::string& key) const {
  const auto& j = Member(key, "a finite number");
  if (!j.is_number()) Fail(key, std::string("expected a finite number, got ") + TypeName(j));
  const double v = j.get<double>();
  if (!std::isfinite(v)) Fail(key, "expected a finite number");
  return v;
}

double JsonView::Double(const std::string& key, double default_value) const {
  return Has(key) ? Double(key) : default_value;
}

double JsonView::DoubleOrNaN(const std::string& key) const {
  if (!Has(key) || value_->at(key).is_null()) return std::numeric_limits<double>::quiet_NaN();
  return Double(key);
}

double JsonView::PositiveDouble(const std::string& key) const {
  const double v = Double(key);
  if (!(v > 0)) Fail(key, fmt::format("expected a number > 0, got {:f}", v));
  return v;
}

double JsonView::NonNegativeDouble(const std::string& key) const {
  const double v = Double(key);
  if (v < 0) Fail(key, fmt::format("expected a number >= 0, got {:f}", v));
  return v;
}

double JsonView::NonNegativeDouble(const std::string& key, double default_value) const {
  return Has(key) ? NonNegativeDouble(key) : default_value;
}

int JsonView::Int(const std::string& key) const {
  const auto& j = Member(key, "an integer");
  if (!j.is_number_integer()) Fail(key, std::string("expected an integer, got ") + TypeName(j));
  // get<int>() would silently wrap values outside int's range.
  const bool fits = j.is_number_unsigned()
                        ? j.get<uint64_t>() <= static_cast<uint64_t>(INT_MAX)
                        : j.get<int64_t>() >= INT_MIN && j.get<int64_t>() <= INT_MAX;
  if (!fits) {
    Fail(key, fmt::format("expected an integer in [{}, {}], got {}", INT_MIN, INT_MAX, j.dump()));
  }
  return j.get<int>();
}

int JsonView::Int(const std::string& key, int default_value) const {
  return Has(key) ? Int(key) : default_value;
}

int JsonView::PositiveInt(const std::string& key) const {
  const int v = Int(key);
  if (v <= 0) Fail(key, fmt::format("expected an integer > 0, got {}", v));
  return v;
}

bool JsonView::Bool(const std::string& key, bool default_value) const {
  if (!Has(key)) return default_value;
  const auto& j = Member(key, "true or false");
  if (!j.is_boolean()) Fail(key, std::string("expected true or false, got ") + TypeName(j));
  return j.get<bool>();
}

std::string JsonView::String(const std::string& key) const {
  const auto& j = Member(key, "a string");
  if (!j.is_string()) Fail(key, std::string("expected a string, got ") + TypeName(j));
  return j.get<std::string>();
}

std::string JsonView::String(const std::string& key, const std::string& default_value) const {
  return Has(key) ? String(key) : default_value;
}

std::vector<double> JsonView::Doubles(const std::string& key, size_t expected_size) const {
  const std::string expected = fmt::format("an array of {} finite numbers", expected_size);
  const auto& j = Member(key, expected.c_str());
  if (!j.is_array() || j.size() != expected_size) Fail(key, "expected " + expected);
  return DoubleArray(key);
}

std::vector<double> JsonView::DoubleArray(const std::string& key) const {
  const auto& j = Member(key, "an array of finite numbers");
  if (!j.is_array()) Fail(key, "expected an array of finite numbers");
  std::vector<double> out;
  for (size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number() || !std::isfinite(j[i].get<double>())) {
      Fail(fmt::format("{}/{}", key, i), "expected a finite number");
    }
    out.push_back(j[i].get<double>());
  }
  return out;
}

Eigen::Vector3d JsonView::Vector3(const std::string& key) const {
  const auto v = Doubles(key, 3);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

Eigen::Matrix3d JsonView::Matrix3(const std::string& key) const {
  const JsonView rows = Array(key);
  if (rows.Size() != 3) Fail(key, "expected a 3x3 matrix as three rows of three numbers");
  Eigen::Matrix3d m;
  for (size_t r = 0; r < 3; ++r) {
    const auto& row = rows.value()[r];
    const std::string row_key = fmt::format("{}/{}", key, r);
    if (!row.is_array() || row.size() != 3) Fail(row_key, "expected a row of 3 numbers");
    for (size_t c = 0; c < 3; ++c) {
      if (!row[c].is_number() || !std::isfinite(row[c].get<double>())) {
        Fail(fmt::format("{}/{}", row_key, c), "expected a finite number");
      }
      m(r, c) = row[c].get<double>();
    }
  }
  return m;
}

size_t EditDistance(const std::string& a, const std::string& b) {
  // d[i][j]: distance of a's first i and b's first j characters.
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    for (size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min(
          {d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);  // two letters swapped
      }
    }
  }
  return d[a.size()][b.size()];
}

std::string DidYouMean(const std::string& got, const std::vector<std::string>& known) {
  const std::string* best = nullptr;
  size_t best_distance = 0;
  for (const std::string& k : known) {
    const size_t d = EditDistance(got, k);
    if (!best || d < best_distance) {
      best = &k;
      best_distance = d;
    }
  }
  if (!best || 3 * best_distance > std::max(got.size(), best->size())) return "";
  return " (did you mean \"" + *best + "\"?)";
}

void JsonView::RequireOnlyKeys(const std::vector<std::string>& known) const {
  if (!value_->is_object()) return;
  for (const auto& item : value_->items()) {
    if (std::find(known.begin(), known.end(), item.key()) != known.end()) continue;
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "\"" : ", \"") + k + "\"";
    Fail(item.key(), "unknown key" + DidYouMean(item.key(), known) + "; expected one of " + list);
  }
}

void JsonView::RequireFormat(const std::string& expected_format) const {
  const std::string got = String("format");
  if (got != expected_format)
    Fail("format", "expected \"" + expected_format + "\", got \"" + got + "\"");
}

}  // namespace lego
