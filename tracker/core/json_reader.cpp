#include "tracker/core/json_reader.h"

#include <climits>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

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
  std::string where = std::to_string(line) + ":" + std::to_string(column);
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

}  // namespace

nlohmann::json ReadJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open file; expected a readable JSON file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    const size_t offset = e.byte > 0 ? e.byte - 1 : 0;
    std::string token = text.substr(std::min(offset, text.size()), 9);
    std::string hint = "expected valid JSON";
    for (const char* bad : {"NaN", "nan", "Infinity", "-Infinity", "inf"}) {
      if (token.rfind(bad, 0) == 0 ||
          (offset > 0 && text.substr(offset - 1, std::string(bad).size()) == bad)) {
        hint = "NaN/Infinity is not a JSON number; expected a finite number";
      }
    }
    throw InputError(path + ":" + DescribePosition(text, offset), hint + " (" + e.what() + ")");
  } catch (const nlohmann::json::out_of_range& e) {
    // e.g. 1e400: valid JSON grammar, but no double holds it.
    throw InputError(path, std::string("number out of range; expected a finite number (") +
                               e.what() + ")");
  }
}

void WriteTextFileAtomic(const std::string& path, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  // A failure here shows up as the open failure below, with the path.
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  const fs::path temp = target.string() + ".tmp" + std::to_string(::getpid());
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
    throw InputError(path, "cannot replace the file (" + ec.message() +
                               "); expected a writable file path");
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
    throw InputError(Where(), "expected an array with an element " + std::to_string(index));
  }
  return JsonView((*value_)[index], file_, path_ + "/" + std::to_string(index));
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

double JsonView::PositiveDouble(const std::string& key) const {
  const double v = Double(key);
  if (!(v > 0)) Fail(key, "expected a number > 0, got " + std::to_string(v));
  return v;
}

double JsonView::NonNegativeDouble(const std::string& key) const {
  const double v = Double(key);
  if (v < 0) Fail(key, "expected a number >= 0, got " + std::to_string(v));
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
    Fail(key, "expected an integer in [" + std::to_string(INT_MIN) + ", " +
                  std::to_string(INT_MAX) + "], got " + j.dump());
  }
  return j.get<int>();
}

int JsonView::Int(const std::string& key, int default_value) const {
  return Has(key) ? Int(key) : default_value;
}

int JsonView::PositiveInt(const std::string& key) const {
  const int v = Int(key);
  if (v <= 0) Fail(key, "expected an integer > 0, got " + std::to_string(v));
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
  const std::string expected =
      "an array of " + std::to_string(expected_size) + " finite numbers";
  const auto& j = Member(key, expected.c_str());
  if (!j.is_array() || j.size() != expected_size) Fail(key, "expected " + expected);
  std::vector<double> out;
  for (size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number() || !std::isfinite(j[i].get<double>())) {
      Fail(key + "/" + std::to_string(i), "expected a finite number");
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
    const std::string row_key = key + "/" + std::to_string(r);
    if (!row.is_array() || row.size() != 3) Fail(row_key, "expected a row of 3 numbers");
    for (size_t c = 0; c < 3; ++c) {
      if (!row[c].is_number() || !std::isfinite(row[c].get<double>())) {
        Fail(row_key + "/" + std::to_string(c), "expected a finite number");
      }
      m(r, c) = row[c].get<double>();
    }
  }
  return m;
}

void JsonView::RequireFormat(const std::string& expected_format) const {
  const std::string got = String("format");
  if (got != expected_format) Fail("format", "expected \"" + expected_format + "\", got \"" + got + "\"");
}

}  // namespace lego
