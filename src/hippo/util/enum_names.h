#pragma once
// One table of names per enum, read both ways: each stage defines
// `const char* ToString(E)` and `E EFromString(const std::string&)` from its
// table (in the stage's .cpp), so the CLI, options.json and the outputs
// spell a value the same way (Python's enums take these names with '-' as '_').
#include <string>

#include "hippo/util/error.h"

namespace hippo {

template <typename E>
struct EnumName {
  E value;
  const char* name;
};

template <typename E, size_t N>
const char* NameOf(const EnumName<E> (&names)[N], E value) {
  for (const EnumName<E>& n : names)
    if (n.value == value) return n.name;
  return "?";
}

// Throws InputError("<what>: 'x' is not one of a, b, c").
template <typename E, size_t N>
E ValueOf(const EnumName<E> (&names)[N], const std::string& name, const std::string& what) {
  std::string all;
  for (const EnumName<E>& n : names) {
    if (name == n.name) return n.value;
    all += std::string(all.empty() ? "" : ", ") + n.name;
  }
  throw InputError(what + ": '" + name + "' is not one of " + all);
}

// Defines `const char* ToString(E)` and `E EFromString(const std::string&)`
// (throwing InputError("<what>: ...")) from one table of {value, name} pairs.
#define HIPPO_ENUM_NAMES(E, what, ...)                                       \
  const char* ToString(E value) {                                            \
    static constexpr EnumName<E> kNames[] = {__VA_ARGS__};                   \
    return NameOf(kNames, value);                                            \
  }                                                                          \
  E E##FromString(const std::string& name) {                                 \
    static constexpr EnumName<E> kNames[] = {__VA_ARGS__};                   \
    return ValueOf(kNames, name, what);                                      \
  }

}  // namespace hippo
