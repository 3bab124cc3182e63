// Replays fuzz/corpus/<target>/ (the seeds) and fuzz/regressions/<target>/
// (inputs that once crashed, hung or leaked under bench/fuzz.sh) through the
// fuzz targets, so that the normal and the sanitizer builds keep them fixed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "../../fuzz/targets.h"

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> FilesIn(const fs::path& dir) {
  std::vector<fs::path> files;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string Bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

int RunTarget(hippo::fuzz::Target target, const std::string& bytes) {
  return target(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
}

const fs::path kFuzzDir = fs::path(HIPPO_SOURCE_DIR) / "fuzz";

}  // namespace

TEST(FuzzCorpus, EverySeedIsAcceptedByItsParser) {
  for (const auto& t : hippo::fuzz::AllTargets()) {
    const auto seeds = FilesIn(kFuzzDir / "corpus" / t.name);
    EXPECT_GE(seeds.size(), 1u) << "no seeds for fuzz target " << t.name;
    for (const fs::path& seed : seeds) {
      hippo::fuzz::TakeOutcome();
      EXPECT_EQ(RunTarget(t.run, Bytes(seed)), 0);
      EXPECT_GE(hippo::fuzz::TakeOutcome().accepted, 1) << seed << " is rejected by every parser";
    }
  }
}

TEST(FuzzCorpus, RegressionsEndInAcceptanceOrInputError) {
  for (const auto& t : hippo::fuzz::AllTargets())
    for (const fs::path& input : FilesIn(kFuzzDir / "regressions" / t.name)) {
      SCOPED_TRACE(input.string());
      EXPECT_NO_THROW(RunTarget(t.run, Bytes(input)));
      const auto o = hippo::fuzz::TakeOutcome();
      EXPECT_GE(o.accepted + o.rejected, 1);
    }
}

// The targets themselves can fail: a truncated seed must be rejected, not
// accepted (a target that swallowed everything would pass the tests above).
TEST(FuzzCorpus, TruncatedSeedsAreRejected) {
  for (const char* name :
       {"ply/binary_le_textured.ply", "image/rgb.png", "results_csv/two_rows.csv"}) {
    const std::string bytes = Bytes(kFuzzDir / "corpus" / name);
    const auto& all = hippo::fuzz::AllTargets();
    const std::string target = fs::path(name).parent_path().string();
    const auto it =
        std::find_if(all.begin(), all.end(), [&](const auto& t) { return t.name == target; });
    ASSERT_NE(it, all.end());
    hippo::fuzz::TakeOutcome();
    RunTarget(it->run, bytes.substr(0, bytes.size() * 2 / 3));
    const auto o = hippo::fuzz::TakeOutcome();
    EXPECT_GE(o.rejected, 1) << name;
    EXPECT_EQ(o.accepted, 0) << name;
  }
}
