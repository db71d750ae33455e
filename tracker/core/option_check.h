#pragma once
// The one helper the XxxOptions::Check() functions use to name the violated
// constraint: every failure is a lego::InputError at "<Options>.<field>", so
// the CLI reports it with exit 2 and the user sees which option to fix.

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
    if (!ok) throw InputError(options_ + "." + field, "must be " + constraint);
  }

  // Throws InputError("<options>.<field>", what) unless ok: for constraints
  // that do not read as "must be ...".
  void Expect(bool ok, const std::string& field, const std::string& what) const {
    if (!ok) throw InputError(options_ + "." + field, what);
  }

 private:
  std::string options_;
};

}  // namespace lego
