#include "hippo/io/results_csv.h"

#include <gtest/gtest.h>

#include <fstream>

#include "../test_data.h"
#include "hippo/util/error.h"

namespace hippo {
namespace {

Eigen::Isometry3d RandomPose(int seed) {
  srand(seed);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(Eigen::Vector4d::Random()).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d::Random();
  return T;
}

TEST(ResultsCsv, RoundTripsExactly) {
  const auto dir = test::TempDir("csv_roundtrip");
  std::vector<PoseResult> in;
  for (int i = 0; i < 20; ++i) in.push_back({1, i, 5, 0.25 * i, RandomPose(i), 0.001 * i});
  WriteResultsCsv(dir / "r.csv", in);
  const auto out = ReadResultsCsv(dir / "r.csv");
  ASSERT_EQ(out.size(), in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].im_id, in[i].im_id);
    EXPECT_EQ(out[i].obj_id, 5);
    EXPECT_DOUBLE_EQ(out[i].score, in[i].score);
    EXPECT_NEAR((out[i].cam_from_obj.matrix() - in[i].cam_from_obj.matrix()).norm(), 0, 1e-12);
  }
}

TEST(ResultsCsv, NonNumericFieldNamesFileAndLine) {
  const auto dir = test::TempDir("csv_bad");
  std::ofstream(dir / "bad.csv") << "scene_id,im_id,obj_id,score,R,t,time\n"
                                 << "1,2,3,0.5,1 0 0 0 1 0 0 0 1,1 2 3,0.1\n"
                                 << "1,2,3,abc,1 0 0 0 1 0 0 0 1,1 2 3,0.1\n";
  try {
    ReadResultsCsv(dir / "bad.csv");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("bad.csv:3"), std::string::npos) << msg;
    EXPECT_NE(msg.find("score"), std::string::npos) << msg;
  }
}

TEST(ResultsCsv, WrongFieldCountAndMissingFile) {
  const auto dir = test::TempDir("csv_bad2");
  std::ofstream(dir / "short.csv") << "1,2,3,0.5,1 0 0 0 1 0 0 0 1,1 2 3\n";
  EXPECT_THROW(ReadResultsCsv(dir / "short.csv"), InputError);
  std::ofstream(dir / "r8.csv") << "1,2,3,0.5,1 0 0 0 1 0 0 0,1 2 3,0.1\n";
  EXPECT_THROW(ReadResultsCsv(dir / "r8.csv"), InputError);
  EXPECT_THROW(ReadResultsCsv(dir / "missing.csv"), InputError);
}

TEST(ResultsCsv, NonFinitePoseIsNotWritten) {
  const auto dir = test::TempDir("csv_nan");
  PoseResult r;
  r.cam_from_obj.translation().x() = std::nan("");
  EXPECT_THROW(WriteResultsCsv(dir / "r.csv", {r}), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "r.csv"));
}

}  // namespace
}  // namespace hippo
