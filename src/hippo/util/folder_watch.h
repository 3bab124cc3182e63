#pragma once
// Waiting for files to appear in folders (a camera driver writing frames):
// Linux inotify, so a new file wakes the reader within a millisecond
// instead of the polling interval; plain sleeping where inotify is not
// available (some network file systems, exhausted watch limits).
#include <filesystem>
#include <vector>

namespace hippo {

class FolderWatch {
 public:
  // Folders that do not exist (yet) are not watched.
  explicit FolderWatch(const std::vector<std::filesystem::path>& dirs);
  ~FolderWatch();
  FolderWatch(const FolderWatch&) = delete;
  FolderWatch& operator=(const FolderWatch&) = delete;

  // Returns once a file was written, moved in or created in a watched
  // folder, or after `timeout_s`; true when something happened (false
  // positives allowed: callers list the folder again either way).
  bool Wait(double timeout_s);
  bool uses_inotify() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

}  // namespace hippo
