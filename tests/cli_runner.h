#pragma once
// Runs the hippo CLI (HIPPO_CLI_PATH) for end-to-end tests.
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace hippo::test {

struct CliRun {
  int code = -1;
  std::string out;
};

// `with_stderr`: capture stderr with stdout (for error messages), else
// stdout only (for JSON results). `shell_prefix` runs first in the same shell
// (e.g. "ulimit -f 100; ").
// Runs a shell command line; returns its exit code and stdout.
inline CliRun RunShell(const std::string& cmd) {
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline CliRun Hippo(const std::string& args, bool with_stderr = true,
                    const std::string& shell_prefix = "") {
  return RunShell(shell_prefix + std::string(HIPPO_CLI_PATH) + " " + args +
                  (with_stderr ? " 2>&1" : " 2>/dev/null"));
}

}  // namespace hippo::test
