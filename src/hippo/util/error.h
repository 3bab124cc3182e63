#pragma once
// Error conventions (DESIGN.md §2): bad user input or options throw
// hippo::InputError whose message names the file or value; invariants use
// assert; expected failures are statuses in result structs, never exceptions.
#include <stdexcept>
#include <string>

namespace hippo {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws InputError("<where>: <what>") when `ok` is false.
inline void Require(bool ok, const std::string& where, const std::string& what) {
  if (!ok) throw InputError(where + ": " + what);
}

}  // namespace hippo
