#include "hippo/util/json_file.h"

#include "hippo/util/error.h"
#include "hippo/util/files.h"

namespace hippo {

nlohmann::json ReadJsonFile(const std::filesystem::path& path) {
  const std::string text = ReadTextFile(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for a number too large for a double (found by fuzzing).
    throw InputError(path.string() + ": malformed JSON (" + e.what() + ")");
  }
}

void WriteJsonFile(const std::filesystem::path& path, const nlohmann::json& j) {
  WriteFileAtomic(path, j.dump(1) + "\n");
}

}  // namespace hippo
