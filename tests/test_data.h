#pragma once
// Where tests find the shared real data (../shared/data beside the checkout,
// or $HIPPO_DATA_DIR). Tests that need it skip with a clear message.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "hippo/util/error.h"

namespace hippo::test {

inline std::filesystem::path SharedData() {
  if (const char* env = std::getenv("HIPPO_DATA_DIR")) return env;
  return std::filesystem::path(HIPPO_SOURCE_DIR) / ".." / "shared" / "data";
}

// A fresh, empty temporary folder for one test. The process id keeps tests
// that ctest runs in parallel (one process per test) out of each other's way.
inline std::filesystem::path TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("hippo_test_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // Removed when the test process exits, unless HIPPO_KEEP_TEST_DIRS is set.
  static std::vector<std::filesystem::path> made;
  if (made.empty() && !std::getenv("HIPPO_KEEP_TEST_DIRS")) {
    std::atexit([] {
      std::error_code ec;
      for (const auto& d : made) std::filesystem::remove_all(d, ec);
    });
  }
  made.push_back(dir);
  return dir;
}

// Runs `f` and expects a hippo::InputError whose message holds every needle.
template <typename F>
void ExpectInputErrorContaining(F&& f, const std::vector<std::string>& needles) {
  try {
    f();
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    for (const auto& n : needles)
      EXPECT_NE(std::string(e.what()).find(n), std::string::npos)
          << "message '" << e.what() << "' lacks '" << n << "'";
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
  }
}

}  // namespace hippo::test

// Skips the test when the shared data folder `sub` is absent.
#define HIPPO_REQUIRE_SHARED(sub)                                                      \
  do {                                                                                 \
    if (!std::filesystem::exists(::hippo::test::SharedData() / (sub)))                 \
      GTEST_SKIP() << "shared data not found: " << (::hippo::test::SharedData() / (sub)) \
                   << " (clone with ../shared beside it, or set HIPPO_DATA_DIR)";      \
  } while (0)
