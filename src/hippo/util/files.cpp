#include "hippo/util/files.h"

#include <unistd.h>

#include <fstream>
#include <sstream>

#include "hippo/util/error.h"

namespace hippo {

namespace {
fs::path TempSibling(const fs::path& path, const char* tag) {
  return path.parent_path() /
         ("." + path.filename().string() + tag + std::to_string(::getpid()));
}

// Creates `dir` (and its parents); throws InputError naming `name` (what the
// user gave: the output folder, the file) when the place is not writable.
void CreateFolder(const fs::path& dir, const fs::path& name) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  Require(!ec, name.string(), "cannot create the folder (" + ec.message() + ")");
}

void Rename(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  Require(!ec, to.string(), "cannot move the finished output into place (" + ec.message() + ")");
}
}  // namespace

std::string ReadTextFile(const fs::path& path) {
  Require(fs::exists(path), path.string(), "file not found");
  Require(fs::is_regular_file(path), path.string(), "not a regular file");
  std::ifstream in(path, std::ios::binary);
  Require(in.good(), path.string(), "cannot open for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteAtomicWith(const fs::path& path, const std::function<void(const fs::path&)>& write) {
  if (!path.parent_path().empty()) CreateFolder(path.parent_path(), path);
  const fs::path tmp = TempSibling(path, ".tmp");
  try {
    write(tmp);
    Rename(tmp, path);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

void WriteFileAtomic(const fs::path& path, const std::string& content) {
  WriteAtomicWith(path, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    Require(out.good(), path.string(), "cannot open for writing");
    out << content;
    out.close();
    Require(out.good(), path.string(), "write failed");
  });
}

StagedDir::StagedDir(fs::path final_path) : final_(std::move(final_path)) {
  if (final_.has_filename() == false) final_ = final_.parent_path();
  staging_ = TempSibling(final_, ".partial");
  std::error_code ec;
  fs::remove_all(staging_, ec);
  CreateFolder(staging_, final_);
}

StagedDir::~StagedDir() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

void StagedDir::Commit() {
  std::error_code ec;
  fs::remove_all(final_, ec);
  Rename(staging_, final_);
  committed_ = true;
}

TempFolder::TempFolder(const std::string& name) {
  path_ = fs::temp_directory_path() / ("hippo_" + name + "_" + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove_all(path_, ec);
  fs::create_directories(path_);
}

TempFolder::~TempFolder() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

}  // namespace hippo
