#pragma once
// Error conventions (DESIGN.md §2): bad user input or options throw
// hippo::InputError whose message names the file or value; invariants use
// assert; expected failures are statuses in result structs, never exceptions.
#include <cmath>
#include <stdexcept>
#include <string>

namespace hippo {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A whole number an int holds: casting any other double to int is undefined
// (what fuzzing found in the readers' ids and counts).
inline bool IsWholeInt(double v) { return v == std::floor(v) && std::abs(v) <= 2147483647.0; }

// Throws InputError("<where>: <what>") when `ok` is false.
inline void Require(bool ok, const std::string& where, const std::string& what) {
  if (!ok) throw InputError(where + ": " + what);
}

}  // namespace hippo
