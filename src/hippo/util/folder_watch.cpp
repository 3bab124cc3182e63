#include "hippo/util/folder_watch.h"

#include <poll.h>
#include <sys/inotify.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <thread>

namespace hippo {

FolderWatch::FolderWatch(const std::vector<std::filesystem::path>& dirs) {
  fd_ = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  if (fd_ < 0) return;
  int watched = 0;
  for (const auto& d : dirs) {
    std::error_code ec;
    if (!std::filesystem::is_directory(d, ec)) continue;
    // CLOSE_WRITE: a file written in place is complete; MOVED_TO: one
    // written elsewhere and renamed in (the atomic way); CREATE: a new
    // folder or a writer that never closes.
    if (::inotify_add_watch(fd_, d.c_str(), IN_CLOSE_WRITE | IN_MOVED_TO | IN_CREATE) >= 0) ++watched;
  }
  if (watched == 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

FolderWatch::~FolderWatch() {
  if (fd_ >= 0) ::close(fd_);
}

bool FolderWatch::Wait(double timeout_s) {
  if (fd_ < 0) {
    // Polling: 2 ms keeps a 30 Hz camera's latency small at little cost.
    std::this_thread::sleep_for(std::chrono::duration<double>(std::min(timeout_s, 0.002)));
    return true;
  }
  pollfd p{fd_, POLLIN, 0};
  const int ms = int(std::max(0.0, timeout_s) * 1000.0 + 0.5);
  if (::poll(&p, 1, ms) <= 0) return false;
  alignas(inotify_event) char buf[4096];
  while (::read(fd_, buf, sizeof buf) > 0) {
  }
  return true;
}

}  // namespace hippo
