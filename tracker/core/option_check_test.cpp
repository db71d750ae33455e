#include "tracker/core/option_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace lego {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The message of the InputError `f` throws ("" if it throws none), and its where().
template <class F>
std::string MessageOf(F f, std::string* where = nullptr) {
  try {
    f();
  } catch (const InputError& e) {
    if (where) *where = e.where();
    return e.what();
  }
  return "";
}

TEST(OptionCheck, CallAndExpectNameTheField) {
  const OptionCheck check("FooOptions");
  EXPECT_EQ(MessageOf([&] { check(true, "a", "positive"); }), "");
  std::string where;
  EXPECT_EQ(MessageOf([&] { check(false, "a", "positive"); }, &where),
            "FooOptions.a: must be positive");
  EXPECT_EQ(where, "FooOptions.a");
  EXPECT_EQ(MessageOf([&] { check.Expect(false, "b", "is odd"); }), "FooOptions.b: is odd");
  EXPECT_EQ(MessageOf([&] { check.Expect(true, "b", "is odd", 3.0); }), "");
  EXPECT_EQ(MessageOf([&] { check.Expect(false, "b", "is odd", 2.5); }),
            "FooOptions.b: is odd (got 2.5)");
  EXPECT_EQ(MessageOf([&] { check.Fail("c", "no"); }), "FooOptions.c: no");
}

TEST(OptionCheck, FiniteRefusesNaNAndInfinities) {
  const OptionCheck check("O");
  EXPECT_EQ(MessageOf([&] { check.Finite("x", 0.0); }), "");
  EXPECT_EQ(MessageOf([&] { check.Finite("x", -1e300); }), "");
  EXPECT_EQ(MessageOf([&] { check.Finite("x", kNaN); }), "O.x: must be finite");
  EXPECT_EQ(MessageOf([&] { check.Finite("x", kInf); }), "O.x: must be finite");
  EXPECT_EQ(MessageOf([&] { check.Finite("x", -kInf); }), "O.x: must be finite");
}

TEST(OptionCheck, RangeIsClosedAtBothEnds) {
  const OptionCheck check("O");
  EXPECT_EQ(MessageOf([&] { check.Range("p", 0.5, 0, 1); }), "");
  EXPECT_EQ(MessageOf([&] { check.Range("p", 0.0, 0, 1); }), "");  // at lo
  EXPECT_EQ(MessageOf([&] { check.Range("p", 1.0, 0, 1); }), "");  // at hi
  EXPECT_EQ(MessageOf([&] { check.Range("p", 1.25, 0, 1); }),
            "O.p: must be finite and in [0, 1] (got 1.25)");
  EXPECT_EQ(MessageOf([&] { check.Range("p", -0.001, 0, 1); }),
            "O.p: must be finite and in [0, 1] (got -0.001)");
  EXPECT_EQ(MessageOf([&] { check.Range("p", kNaN, 0, 1); }),
            "O.p: must be finite and in [0, 1] (got nan)");
  // A bound as wide as the whole line still refuses infinity; numbers are %g.
  EXPECT_EQ(MessageOf([&] { check.Range("t", kInf, -1e6, 1e6); }),
            "O.t: must be finite and in [-1e+06, 1e+06] (got inf)");
  EXPECT_EQ(MessageOf([&] { check.Range("t", 1234567.0, -1e6, 1e6); }),
            "O.t: must be finite and in [-1e+06, 1e+06] (got 1.23457e+06)");
}

TEST(OptionCheck, RangeAboveIsOpenBelowAndClosedAbove) {
  const OptionCheck check("O");
  EXPECT_EQ(MessageOf([&] { check.RangeAbove("s", 0.005, 0, 0.01); }), "");
  EXPECT_EQ(MessageOf([&] { check.RangeAbove("s", 0.01, 0, 0.01); }), "");  // at hi
  EXPECT_EQ(MessageOf([&] { check.RangeAbove("s", 0.0, 0, 0.01); }),        // at lo
            "O.s: must be finite and in (0, 0.01] (got 0)");
  EXPECT_EQ(MessageOf([&] { check.RangeAbove("s", 0.02, 0, 0.01); }),
            "O.s: must be finite and in (0, 0.01] (got 0.02)");
  EXPECT_EQ(MessageOf([&] { check.RangeAbove("s", kNaN, 0.5, 1); }),
            "O.s: must be finite and in (0.5, 1] (got nan)");
}

TEST(OptionCheck, PositiveRefusesZero) {
  const OptionCheck check("O");
  EXPECT_EQ(MessageOf([&] { check.Positive("m", 1e-9); }), "");
  EXPECT_EQ(MessageOf([&] { check.Positive("m", 0.0); }), "O.m: must be finite and > 0 (got 0)");
  EXPECT_EQ(MessageOf([&] { check.Positive("m", -2.0); }), "O.m: must be finite and > 0 (got -2)");
  EXPECT_EQ(MessageOf([&] { check.Positive("m", kInf); }), "O.m: must be finite and > 0 (got inf)");
  EXPECT_EQ(MessageOf([&] { check.Positive("m", kNaN); }), "O.m: must be finite and > 0 (got nan)");
}

TEST(OptionCheck, NonNegativeAcceptsZero) {
  const OptionCheck check("O");
  EXPECT_EQ(MessageOf([&] { check.NonNegative("n", 0.0); }), "");
  EXPECT_EQ(MessageOf([&] { check.NonNegative("n", 3.0); }), "");
  EXPECT_EQ(MessageOf([&] { check.NonNegative("n", -0.5); }),
            "O.n: must be finite and >= 0 (got -0.5)");
  EXPECT_EQ(MessageOf([&] { check.NonNegative("n", kNaN); }),
            "O.n: must be finite and >= 0 (got nan)");
}

}  // namespace
}  // namespace lego
