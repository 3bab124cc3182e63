// External prior protocol failures: each is DreamStatus::kPriorFailed with a
// message naming the problem, never a crash or an exception.
#include "hippo/dreamer/external_prior.h"

#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "../test_data.h"
#include "hippo/dreamer/dreamer.h"
#include "hippo/io/scene.h"
#include "hippo/io/image_io.h"
#include "hippo/synth/procedural.h"
#include "hippo/synth/synth.h"
#include "hippo/util/error.h"
#include "hippo/util/process.h"

namespace hippo {
namespace {

namespace fs = std::filesystem;

class ExternalPriorTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const fs::path dir = test::TempDir("external_prior_scene") / "scene";
    SynthOptions o;
    o.trajectory.num_frames = 1;
    o.width = 320, o.height = 240;
    SynthesizeScene(MakeDemoObject(), o, dir);
    const Scene scene = Scene::Open(dir);
    frame_ = new RgbdFrame(scene.LoadFrame(0));
    mask_ = new MaskImage(scene.LoadMask(0, 0, true));
  }
  static void TearDownTestSuite() {
    delete frame_;
    delete mask_;
  }

  static DreamerResult Run(const std::vector<std::string>& cmd, double timeout_s = 20,
                           const fs::path& job_dir = {}) {
    DreamerOptions o;
    o.backend = PriorBackend::kExternal;
    o.external.command = cmd;
    o.external.timeout_s = timeout_s;
    o.external.job_dir = job_dir.string();
    DreamerResult r;
    EXPECT_NO_THROW(r = Dream(*frame_, *mask_, o)) << cmd[0];
    EXPECT_EQ(r.status, DreamStatus::kPriorFailed) << cmd[0] << ": " << r.message;
    EXPECT_TRUE(r.mesh.triangles_.empty());
    std::cout << "[ message ] " << r.message << "\n";
    return r;
  }

  static RgbdFrame* frame_;
  static MaskImage* mask_;
};
RgbdFrame* ExternalPriorTest::frame_ = nullptr;
MaskImage* ExternalPriorTest::mask_ = nullptr;

bool Has(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

TEST_F(ExternalPriorTest, ExitCodeOne) {
  const DreamerResult r = Run({"false"});
  EXPECT_TRUE(Has(r.message, "exited with code 1")) << r.message;
  EXPECT_TRUE(Has(r.message, "false")) << "names the command: " << r.message;
}

TEST_F(ExternalPriorTest, NonexistentProgram) {
  const DreamerResult r = Run({"/nonexistent/hippo-prior-xyz"});
  EXPECT_TRUE(Has(r.message, "could not be started")) << r.message;
  EXPECT_TRUE(Has(r.message, "/nonexistent/hippo-prior-xyz")) << r.message;
}

TEST_F(ExternalPriorTest, TimeOut) {
  // Not {"sleep", "5"}: the job folder is appended to argv, and GNU sleep
  // rejects "sleep 5 <folder>" at once (exit 1). sh -c receives the folder as $0.
  const auto t0 = std::chrono::steady_clock::now();
  const DreamerResult r = Run({"/bin/sh", "-c", "sleep 5"}, 0.5);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(Has(r.message, "timed out")) << r.message;
  EXPECT_LT(s, 3.0) << "the command was not killed at the time-out";
}

TEST_F(ExternalPriorTest, MalformedOutput) {
  const DreamerResult r =
      Run({"/bin/sh", "-c",
           "mkdir -p \"$0/output\" && echo garbage > \"$0/output/prior.ply\" && echo garbage > "
           "\"$0/output/first_view.ply\""});
  EXPECT_TRUE(Has(r.message, "prior.ply") || Has(r.message, "first_view.ply")) << r.message;
}

TEST_F(ExternalPriorTest, NoOutput) {
  const DreamerResult r = Run({"true"});
  EXPECT_TRUE(Has(r.message, "prior.ply")) << r.message;
  EXPECT_TRUE(Has(r.message, "wrote no")) << r.message;
}

TEST_F(ExternalPriorTest, EmptyCommandIsInputError) {
  DreamerOptions o;
  o.backend = PriorBackend::kExternal;
  EXPECT_THROW(Dream(*frame_, *mask_, o), InputError);
  o.external.command = {"true"};
  o.external.timeout_s = 0;
  EXPECT_THROW(Dream(*frame_, *mask_, o), InputError);
}

TEST_F(ExternalPriorTest, JobInputIsWrittenAndKept) {
  const fs::path job = test::TempDir("external_prior_job") / "job";
  ExternalPriorOptions o;
  o.command = {"true"};
  o.job_dir = job.string();
  EXPECT_THROW(RunExternalPrior(*frame_, *mask_, o), InputError);
  for (const char* f : {"rgb.png", "mask.png", "depth.png", "camera.json"})
    EXPECT_TRUE(fs::exists(job / "input" / f)) << f;
  const MaskImage m = ReadMaskImage(job / "input" / "mask.png");
  ASSERT_TRUE(m.SameSize(mask_->width, mask_->height));
  for (size_t i = 0; i < m.data.size(); ++i) ASSERT_EQ(m.data[i] != 0, mask_->data[i] != 0);
  const auto depth = ReadPng16(job / "input" / "depth.png");
  for (size_t i = 0; i < depth.data.size(); i += 97)
    ASSERT_NEAR(depth.data[i] * 1e-3, frame_->depth.data[i], 0.0006);
}

// A prior command that hangs with children (a Python server, a shell with a
// background job): the time-out kills the whole process group, so no child
// is left running on the robot's computer.
TEST_F(ExternalPriorTest, TimeOutKillsTheChildrenToo) {
  const fs::path job = test::TempDir("external_prior_children") / "job";
  const DreamerResult r =
      Run({"/bin/sh", "-c", "sleep 60 & echo $! > \"$0/child.pid\"; sleep 60"}, 0.5, job);
  EXPECT_TRUE(Has(r.message, "timed out")) << r.message;
  std::ifstream in(job / "child.pid");
  int pid = 0;
  ASSERT_TRUE(in >> pid) << "the command did not start its child";
  // Dead, or a zombie waiting for its reaper (in a container init may be slow).
  auto alive = [pid] {
    if (::kill(pid, 0) != 0) return false;
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string field;
    for (int i = 0; i < 3 && stat >> field; ++i) {
    }
    return field != "Z" && field != "X";
  };
  for (int i = 0; i < 100 && alive(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_FALSE(alive()) << "child " << pid << " of the timed-out command is still running";
  if (alive()) ::kill(pid, SIGKILL);
}

// A runaway command's 300 MB prior.ply (sparse: costs no disk) is refused
// from its size before a byte is read, so memory stays bounded.
TEST_F(ExternalPriorTest, HugeOutputIsRejectedBeforeReading) {
  const double rss0 = PeakRssMiB();
  const DreamerResult r = Run({"/bin/sh", "-c",
                               "mkdir -p \"$0/output\" && truncate -s 300M \"$0/output/prior.ply\" && "
                               "cp \"$0/output/prior.ply\" \"$0/output/first_view.ply\""});
  EXPECT_TRUE(Has(r.message, "prior.ply")) << r.message;
  EXPECT_TRUE(Has(r.message, "over the limit")) << r.message;
  EXPECT_LT(PeakRssMiB() - rss0, 50.0) << "the file was read";
}

// A small PLY whose header claims two billion vertices is refused by the
// header check, not by an allocation that fails (or succeeds) on the way.
TEST_F(ExternalPriorTest, HeaderClaimingBillionsOfPointsIsRejected) {
  const double rss0 = PeakRssMiB();
  const DreamerResult r = Run(
      {"/bin/sh", "-c",
       "mkdir -p \"$0/output\" && for f in prior first_view; do printf 'ply\\nformat "
       "binary_little_endian 1.0\\nelement vertex 2000000000\\nproperty float x\\nproperty "
       "float y\\nproperty float z\\nend_header\\n0123456789ab' > \"$0/output/$f.ply\"; done"});
  EXPECT_TRUE(Has(r.message, "exceeds the file size")) << r.message;
  EXPECT_LT(PeakRssMiB() - rss0, 50.0);
}

}  // namespace
}  // namespace hippo
