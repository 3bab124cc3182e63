#pragma once
// File helpers that keep outputs whole: a file is written to a temporary name
// and renamed into place, a folder is built in a staging folder and renamed on
// Commit(), so a failure never leaves a half-written result behind.
#include <filesystem>
#include <functional>
#include <string>

namespace hippo {

namespace fs = std::filesystem;

// Reads a whole text file; throws InputError naming the file when it cannot.
std::string ReadTextFile(const fs::path& path);

// A regular file exists at `path`. Never throws: a name the system refuses
// (too long, no permission on a folder) is no file. std::filesystem::exists
// throws filesystem_error there (found by fuzzing an OBJ's mtllib line).
bool IsFile(const fs::path& path);

// " (<strerror(errno)>)" when errno is set, else "": for write errors.
std::string ErrnoText();

// Throws InputError naming `path` unless it is a readable regular file.
void RequireFile(const fs::path& path);

// Writes `content` to `path` atomically (temporary file + rename).
void WriteFileAtomic(const fs::path& path, const std::string& content);

// Calls `write(tmp_path)` to produce the file, then renames tmp_path to
// `path`. The temporary file is removed when `write` throws.
void WriteAtomicWith(const fs::path& path, const std::function<void(const fs::path&)>& write);

// A folder that appears at `final_path` only when Commit() is called; until
// then everything is written below path(). The destructor removes an
// uncommitted staging folder. An existing final_path is replaced on Commit().
class StagedDir {
 public:
  explicit StagedDir(fs::path final_path);
  ~StagedDir();
  StagedDir(const StagedDir&) = delete;
  StagedDir& operator=(const StagedDir&) = delete;

  const fs::path& path() const { return staging_; }
  void Commit();

 private:
  fs::path final_;
  fs::path staging_;
  bool committed_ = false;
};

// A fresh folder under the system temp folder, removed with its contents by
// the destructor (benchmarks' scratch scenes).
class TempFolder {
 public:
  explicit TempFolder(const std::string& name);
  ~TempFolder();
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

}  // namespace hippo
