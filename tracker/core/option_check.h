#pragma once
// The one helper the XxxOptions::Check() functions use to name the violated
// constraint: every failure is a lego::InputError at "<Options>.<field>", so
// the CLI reports it with exit 2 and the user sees which option to fix.
//
// Numbers in the messages are written as "{:g}" (printf "%g", the same text
// as `std::ostream << double` at its default precision), e.g. "0.01", "1e+06",
// "nan", "inf".

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <utility>

#include "tracker/core/input_error.h"

namespace lego {

class OptionCheck {
 public:
  // `options`: the struct's name as the messages show it, e.g. "FmocOptions".
  explicit OptionCheck(std::string options) : options_(std::move(options)) {}

  // Throws InputError("<options>.<field>", "must be <constraint>") unless ok.
  void operator()(bool ok, const std::string& field, const std::string& constraint) const {
    if (!ok) Fail(field, "must be " + constraint);
  }

  // Throws InputError("<options>.<field>", what) unless ok: for constraints
  // that do not read as "must be ...".
  void Expect(bool ok, const std::string& field, const std::string& what) const {
    if (!ok) Fail(field, what);
  }

  // Throws InputError("<options>.<field>", "<what> (got <got>)") unless ok:
  // as Expect, naming the offending value.
  void Expect(bool ok, const std::string& field, const std::string& what, double got) const {
    if (!ok) Fail(field, fmt::format("{} (got {:g})", what, got));
  }

  // Always throws InputError("<options>.<field>", what).
  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    throw InputError(options_ + "." + field, what);
  }

  // Requires v finite: "must be finite".
  void Finite(const std::string& field, double v) const {
    if (!std::isfinite(v)) Fail(field, "must be finite");
  }

  // Requires v finite and lo <= v <= hi (NaN fails):
  // "must be finite and in [<lo>, <hi>] (got <v>)".
  void Range(const std::string& field, double v, double lo, double hi) const {
    if (!(std::isfinite(v) && v >= lo && v <= hi)) {
      Fail(field, fmt::format("must be finite and in [{:g}, {:g}] (got {:g})", lo, hi, v));
    }
  }

  // Requires v finite and lo < v <= hi (NaN fails):
  // "must be finite and in (<lo>, <hi>] (got <v>)".
  void RangeAbove(const std::string& field, double v, double lo, double hi) const {
    if (!(std::isfinite(v) && v > lo && v <= hi)) {
      Fail(field, fmt::format("must be finite and in ({:g}, {:g}] (got {:g})", lo, hi, v));
    }
  }

  // Requires v finite and v > 0 (NaN fails): "must be finite and > 0 (got <v>)".
  void Positive(const std::string& field, double v) const {
    if (!(std::isfinite(v) && v > 0)) {
      Fail(field, fmt::format("must be finite and > 0 (got {:g})", v));
    }
  }

  // Requires v finite and v >= 0 (NaN fails): "must be finite and >= 0 (got <v>)".
  void NonNegative(const std::string& field, double v) const {
    if (!(std::isfinite(v) && v >= 0)) {
      Fail(field, fmt::format("must be finite and >= 0 (got {:g})", v));
    }
  }

 private:
  std::string options_;
};

}  // namespace lego
