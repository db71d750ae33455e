#pragma once

#include <stdexcept>
#include <string>

namespace lego {

// Bad input from outside the program: a file, an option, a command-line value.
// The message always names where (file and JSON path, or the flag) and what was
// expected, so a user can fix the input without reading code. The CLI turns it
// into exit code 2.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& where, const std::string& what_is_wrong)
      : std::runtime_error(where + ": " + what_is_wrong), where_(where) {}
  const std::string& where() const { return where_; }

 private:
  std::string where_;
};

}  // namespace lego
