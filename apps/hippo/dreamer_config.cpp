// `--dreamer-config FILE.json`: every dreamer option (DreamerOptions::ToJson,
// e.g. all of HullOptions) without a flag per field.
#include "commands.h"
#include "hippo/util/json_file.h"

namespace hippo::cli {

void AddDreamerConfig(CLI::App* cmd, std::string* path) {
  cmd->add_option("--dreamer-config", *path,
                  "JSON patch of the dreamer options (options.json's \"dreamer\" block); its keys "
                  "override the flags");
}

DreamerOptions WithDreamerConfig(const DreamerOptions& o, const std::string& path) {
  if (path.empty()) return o;
  return o.Patched(ReadJsonFile(path), path);
}

}  // namespace hippo::cli
