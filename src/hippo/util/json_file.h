#pragma once
// JSON files with errors that name the file (nlohmann's own messages do not).
#include <filesystem>
#include <nlohmann/json.hpp>

#include "hippo/util/error.h"

namespace hippo {

// Parses a JSON file; throws InputError "<file>: malformed JSON (...)".
nlohmann::json ReadJsonFile(const std::filesystem::path& path);

// Writes `j` pretty-printed, atomically.
void WriteJsonFile(const std::filesystem::path& path, const nlohmann::json& j);

// Runs `read` and turns any nlohmann type or key error into an InputError
// naming `where` (the file and the entry being read).
template <typename F>
auto WithJsonContext(const std::string& where, F&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(where + ": " + e.what());
  }
}

}  // namespace hippo
