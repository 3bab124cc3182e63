// util/files: atomic files and staged folders never leave partial results.
#include "hippo/util/files.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <set>

#include "../test_data.h"
#include "hippo/util/error.h"
#include "hippo/util/json_file.h"

namespace hippo {
namespace {

std::set<std::string> Names(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

TEST(Files, StagedDirLeavesNothingWhenNotCommitted) {
  const auto root = test::TempDir("files_staged_abandon");
  const fs::path final_dir = root / "out";
  fs::path staging;
  {
    StagedDir staged(final_dir);
    staging = staged.path();
    ASSERT_TRUE(fs::is_directory(staging));
    EXPECT_NE(staging, final_dir);
    EXPECT_EQ(staging.parent_path(), root);  // same file system: rename is atomic
    std::ofstream(staging / "a.txt") << "partial";
    fs::create_directories(staging / "sub");
    std::ofstream(staging / "sub" / "b.txt") << "partial";
    EXPECT_FALSE(fs::exists(final_dir));
  }
  EXPECT_FALSE(fs::exists(staging));
  EXPECT_FALSE(fs::exists(final_dir));
  EXPECT_TRUE(Names(root).empty());
}

TEST(Files, StagedDirAbandonedLeavesAnExistingFolderAlone) {
  const auto root = test::TempDir("files_staged_keep");
  fs::create_directories(root / "out");
  std::ofstream(root / "out" / "old.txt") << "old";
  {
    StagedDir staged(root / "out");
    std::ofstream(staged.path() / "new.txt") << "new";
  }
  EXPECT_EQ(ReadTextFile(root / "out" / "old.txt"), "old");
  EXPECT_FALSE(fs::exists(root / "out" / "new.txt"));
  EXPECT_EQ(Names(root), std::set<std::string>{"out"});
}

TEST(Files, StagedDirCommitReplacesAnExistingFolder) {
  const auto root = test::TempDir("files_staged_commit");
  fs::create_directories(root / "out" / "old_sub");
  std::ofstream(root / "out" / "old.txt") << "old";
  std::ofstream(root / "out" / "keep.txt") << "old";
  fs::path staging;
  {
    StagedDir staged(root / "out");
    staging = staged.path();
    std::ofstream(staged.path() / "new.txt") << "new";
    std::ofstream(staged.path() / "keep.txt") << "new";
    staged.Commit();
    EXPECT_FALSE(fs::exists(staging));
  }
  EXPECT_EQ(Names(root / "out"), (std::set<std::string>{"keep.txt", "new.txt"}));
  EXPECT_EQ(ReadTextFile(root / "out" / "new.txt"), "new");
  EXPECT_EQ(ReadTextFile(root / "out" / "keep.txt"), "new");
  EXPECT_EQ(Names(root), std::set<std::string>{"out"});  // no staging folder left
}

// A run killed with -9 leaves its staging folder (and, between Commit's two
// renames, the old output) beside the output; the next run removes those of
// dead processes and leaves a live process's alone.
TEST(Files, StagedDirRemovesStaleStagingOfDeadRuns) {
  const auto root = test::TempDir("files_staged_stale");
  const std::string live = "1";  // init: always alive
  for (const std::string& n :
       std::vector<std::string>{".out.partial2147480", ".out.old2147481", ".out.tmp2147482",
                                ".out.partial" + live, ".other.partial2147480", ".out.partialx",
                                ".out.partial99999999999999999999"})
    fs::create_directories(root / n);
  {
    StagedDir staged(root / "out");
    staged.Commit();
  }
  EXPECT_EQ(Names(root),
            (std::set<std::string>{"out", ".out.partial" + live, ".other.partial2147480",
                                   ".out.partialx", ".out.partial99999999999999999999"}));
}

TEST(Files, StagedDirCommitCreatesAFreshFolder) {
  const auto root = test::TempDir("files_staged_fresh");
  {
    StagedDir staged(root / "deeper" / "out");
    std::ofstream(staged.path() / "x.txt") << "x";
    staged.Commit();
  }
  EXPECT_EQ(ReadTextFile(root / "deeper" / "out" / "x.txt"), "x");
  EXPECT_EQ(Names(root / "deeper"), std::set<std::string>{"out"});
}

TEST(Files, WriteFileAtomicLeavesNoTempFiles) {
  const auto root = test::TempDir("files_atomic");
  WriteFileAtomic(root / "a.txt", "first");
  WriteFileAtomic(root / "a.txt", "second, longer content");
  WriteFileAtomic(root / "sub" / "b.txt", "");  // parent folder is created
  WriteJsonFile(root / "c.json", nlohmann::json{{"k", 1}});
  EXPECT_EQ(ReadTextFile(root / "a.txt"), "second, longer content");
  EXPECT_EQ(ReadTextFile(root / "sub" / "b.txt"), "");
  EXPECT_EQ(ReadJsonFile(root / "c.json").at("k").get<int>(), 1);
  EXPECT_EQ(Names(root), (std::set<std::string>{"a.txt", "c.json", "sub"}));
  EXPECT_EQ(Names(root / "sub"), std::set<std::string>{"b.txt"});
}

TEST(Files, WriteAtomicWithRemovesTheTempFileWhenWriteThrows) {
  const auto root = test::TempDir("files_atomic_throw");
  WriteFileAtomic(root / "a.txt", "original");
  EXPECT_THROW(WriteAtomicWith(root / "a.txt",
                               [](const fs::path& tmp) {
                                 std::ofstream(tmp) << "half";
                                 throw InputError("boom");
                               }),
               InputError);
  EXPECT_EQ(ReadTextFile(root / "a.txt"), "original");
  EXPECT_EQ(Names(root), std::set<std::string>{"a.txt"});
}

TEST(Files, ReadTextFileNamesAMissingFile) {
  const auto root = test::TempDir("files_missing");
  try {
    ReadTextFile(root / "absent.txt");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find((root / "absent.txt").string()), std::string::npos);
  }
  EXPECT_THROW(ReadTextFile(root), InputError);  // a folder is not a file
}

}  // namespace
}  // namespace hippo
