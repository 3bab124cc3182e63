// Faults that lose nothing (issue 20): a file-size limit and a full disk give
// exit 2 naming the file, and leave no output, partial or final, behind.
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "../cli_runner.h"
#include "../test_data.h"

namespace fs = std::filesystem;
using hippo::test::CliRun;

namespace {

const fs::path& Scene() {
  static const fs::path dir = [] {
    const fs::path d = hippo::test::TempDir("cli_faults_scene") / "scene";
    const CliRun r =
        hippo::test::Hippo("synth --trajectory orbit --frames 12 --noise --out " + d.string());
    EXPECT_EQ(r.code, 0) << r.out;
    return d;
  }();
  return dir;
}

// The commands that write outputs, each with the --out it is given.
std::vector<std::string> Writers(const fs::path& out) {
  const std::string s = Scene().string(), o = " --out " + out.string();
  return {"track --quiet --scene " + s + o, "dream --im-id 0 --scene " + s + o,
          "synth --trajectory orbit --frames 3" + o};
}

// Nothing named after `out` is left in its folder: no final folder, no
// .partial or .tmp sibling.
void ExpectNothingLeft(const fs::path& out, const std::string& cmd) {
  for (const auto& e : fs::directory_iterator(out.parent_path()))
    EXPECT_NE(e.path().filename().string().rfind(out.filename().string(), 0), 0u)
        << cmd << " left " << e.path();
}

// Runs each writer into root/outK (after `shell_prefix`): exit 2, a message
// naming the file in its staging folder (.outK.partialPID/...) and why the
// write failed, and nothing left behind.
void ExpectEveryWriterFailsCleanly(const fs::path& root, const std::string& shell_prefix) {
  for (size_t k = 0; k < Writers("").size(); ++k) {
    const fs::path out = root / ("out" + std::to_string(k));
    const std::string c = Writers(out)[k];
    const CliRun r = hippo::test::Hippo(c, true, shell_prefix);
    EXPECT_EQ(r.code, 2) << c << ": " << r.out;
    EXPECT_NE(r.out.find(out.filename().string() + ".partial"), std::string::npos)
        << c << ": " << r.out;
    EXPECT_NE(r.out.find("write failed ("), std::string::npos) << c << ": " << r.out;
    EXPECT_EQ(r.out.find("internal error"), std::string::npos) << c << ": " << r.out;
    ExpectNothingLeft(out, c);
  }
}

}  // namespace

// ulimit -f: the kernel refuses writes past the limit (EFBIG; hippo ignores
// SIGXFSZ so that it sees the error instead of dying). 40 blocks of 512
// bytes: the scene's small files fit, a mesh or an image does not.
TEST(CliFaults, FileSizeLimitIsExitTwoNamingTheFile) {
  ExpectEveryWriterFailsCleanly(hippo::test::TempDir("cli_faults_ulimit"), "ulimit -f 40; ");
}

// A real full disk (ENOSPC): a 32 KiB tmpfs, smaller than any writer's output.
// Needs root (mount); skipped otherwise.
TEST(CliFaults, FullDiskIsExitTwoNamingTheFile) {
  const fs::path root = hippo::test::TempDir("cli_faults_tmpfs");
  if (::mount("tmpfs", root.c_str(), "tmpfs", 0, "size=32k") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here (needs root): " << std::strerror(errno);
  ExpectEveryWriterFailsCleanly(root, "");
  EXPECT_TRUE(fs::is_empty(root)) << "the disk is not free again";
  ::umount(root.c_str());
}
