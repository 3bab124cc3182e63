#include "hippo/dreamer/external_prior.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "hippo/io/image_io.h"
#include "hippo/io/mesh_io.h"
#include "hippo/util/error.h"
#include "hippo/util/files.h"
#include "hippo/util/json_file.h"

namespace hippo {

void ExternalPriorOptions::Check() const {
  Require(!command.empty() && !command[0].empty(), "external prior",
          "no command given (--prior-cmd)");
  Require(timeout_s > 0, "external prior", "timeout must be > 0 s");
  Require(max_output_mb > 0, "external prior", "max_output_mb must be > 0");
}

void WriteJobInput(const fs::path& job, const RgbdFrame& f, const MaskImage& mask) {
  fs::create_directories(job / "input");
  fs::create_directories(job / "output");
  WritePng(job / "input" / "rgb.png", f.color);
  MaskImage m = mask;
  for (auto& v : m.data) v = v ? 255 : 0;
  WritePng(job / "input" / "mask.png", m);
  Image<uint16_t> depth(f.depth.width, f.depth.height, 1, 0);
  for (size_t i = 0; i < depth.data.size(); ++i)
    depth.data[i] = uint16_t(std::clamp(std::lround(f.depth.data[i] * 1000.0), 0L, 65535L));
  WritePng16(job / "input" / "depth.png", depth);
  const Eigen::Matrix3d K = f.camera.K();
  nlohmann::json cam = {{"K", {{K(0, 0), K(0, 1), K(0, 2)}, {K(1, 0), K(1, 1), K(1, 2)}, {K(2, 0), K(2, 1), K(2, 2)}}},
                        {"width", f.camera.width},
                        {"height", f.camera.height},
                        {"depth_unit_m", 0.001}};
  WriteJsonFile(job / "input" / "camera.json", cam);
}

namespace {

std::string Joined(const std::vector<std::string>& argv) {
  std::string s;
  for (const auto& a : argv) s += (s.empty() ? "" : " ") + a;
  return s;
}

// Runs argv without a shell; returns a description of the failure, or "".
std::string RunWithTimeout(const std::vector<std::string>& argv, double timeout_s) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return "fork failed";
  if (pid == 0) {
    setpgid(0, 0);  // own process group, so a time-out kills its children too
    execvp(args[0], args.data());
    _exit(127);
  }
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  while (true) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > timeout_s) {
      kill(-pid, SIGKILL);
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return "timed out after " + std::to_string(timeout_s) + " s";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) return "could not be started (exit 127)";
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
    return "exited with code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
  return "";
}

}  // namespace

ExternalPrior ReadExternalPriorOutput(const fs::path& dir, const ExternalPriorOptions& o) {
  ExternalPrior out;
  const fs::path prior = dir / "prior.ply", first = dir / "first_view.ply", meta = dir / "meta.json";
  const bool has_meta = IsFile(meta);  // optional
  for (const fs::path& p : {prior, first, meta}) {
    if (p == meta && !has_meta) continue;
    Require(IsFile(p), p.string(), "the prior command wrote no " + p.filename().string());
    const double mb = double(fs::file_size(p)) / 1e6;
    Require(mb <= o.max_output_mb, p.string(),
            "is " + std::to_string(int(mb)) + " MB, over the limit of " +
                std::to_string(int(o.max_output_mb)) + " MB (max_output_mb)");
  }
  out.prior = ReadPointCloud(prior);
  out.first_view = ReadPointCloud(first);
  for (const auto* c : {&out.prior, &out.first_view})
    for (const auto& p : c->points_)
      Require(p.allFinite(), (c == &out.prior ? prior : first).string(), "non-finite coordinate");
  if (has_meta) out.meta = ReadJsonFile(meta).dump();
  return out;
}

ExternalPrior RunExternalPrior(const RgbdFrame& frame, const MaskImage& mask,
                               const ExternalPriorOptions& o) {
  o.Check();
  const bool temp = o.job_dir.empty();
  const fs::path job = temp ? fs::temp_directory_path() /
                                  ("hippo_prior_job_" + std::to_string(::getpid()) + "_" +
                                   std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()))
                            : fs::path(o.job_dir);
  struct Cleanup {
    fs::path dir;
    bool active;
    ~Cleanup() {
      std::error_code ec;
      if (active) fs::remove_all(dir, ec);
    }
  } cleanup{job, temp && !o.keep_job};
  std::error_code ec;
  fs::remove_all(job / "output", ec);
  WriteJobInput(job, frame, mask);
  std::vector<std::string> argv = o.command;
  argv.push_back(job.string());
  const std::string failure = RunWithTimeout(argv, o.timeout_s);
  Require(failure.empty(), "external prior command '" + Joined(o.command) + "'", failure);
  return ReadExternalPriorOutput(job / "output", o);
}

}  // namespace hippo
