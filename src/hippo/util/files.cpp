#include "hippo/util/files.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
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

// The staging folders and temporary files (".<name>.partial<pid>",
// ".<name>.old<pid>", ".<name>.tmp<pid>") that a killed run left beside
// `path`: those whose process is gone are removed.
void RemoveStaleSiblings(const fs::path& path) {
  std::error_code ec;
  const std::string prefix = "." + path.filename().string() + ".";
  for (const auto& e : fs::directory_iterator(path.parent_path().empty() ? "." : path.parent_path(), ec)) {
    const std::string n = e.path().filename().string();
    if (n.compare(0, prefix.size(), prefix) != 0) continue;
    for (const char* tag : {"partial", "old", "tmp"}) {
      const std::string head = prefix + tag;
      if (n.compare(0, head.size(), head) != 0 || n.size() == head.size()) continue;
      const std::string pid = n.substr(head.size());
      if (pid.size() > 9 || pid.find_first_not_of("0123456789") != std::string::npos) continue;
      if (::kill(::pid_t(std::stol(pid)), 0) != 0 && errno == ESRCH) fs::remove_all(e.path(), ec);
    }
  }
}

void Rename(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  Require(!ec, to.string(), "cannot move the finished output into place (" + ec.message() + ")");
}
}  // namespace

bool IsFile(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

void RequireFile(const fs::path& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  Require(st.type() != fs::file_type::not_found, path.string(), "file not found");
  Require(!ec, path.string(), "cannot be read (" + ec.message() + ")");
  Require(fs::is_regular_file(st), path.string(), "not a regular file");
}

std::string ErrnoText() { return errno ? std::string(" (") + std::strerror(errno) + ")" : ""; }

std::string ReadTextFile(const fs::path& path) {
  RequireFile(path);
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
    errno = 0;
    std::ofstream out(tmp, std::ios::binary);
    Require(out.good(), path.string(), "cannot open for writing" + ErrnoText());
    out << content;
    out.close();
    // errno says why (a full disk, a file-size limit): the stream does not.
    Require(out.good(), path.string(), "write failed" + ErrnoText());
  });
}

StagedDir::StagedDir(fs::path final_path) : final_(std::move(final_path)) {
  if (final_.has_filename() == false) final_ = final_.parent_path();
  staging_ = TempSibling(final_, ".partial");
  RemoveStaleSiblings(final_);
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
  // Two renames, each atomic: a kill between them leaves final_ absent, never
  // half deleted (removing the old folder in place would be neither).
  std::error_code ec;
  const fs::path old = TempSibling(final_, ".old");
  fs::remove_all(old, ec);
  if (fs::exists(final_)) Rename(final_, old);
  Rename(staging_, final_);
  fs::remove_all(old, ec);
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
