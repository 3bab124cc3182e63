// Colour confidence (issue 18 item 2): the dreamer marks the colours it
// invents, the PLY files carry the values, and the refiner's photometric
// term follows them.
#include <gtest/gtest.h>

#include "../test_data.h"
#include "dreamer_test_util.h"
#include "hippo/dreamer/dreamer.h"
#include "hippo/geometry/vertex_confidence.h"
#include "hippo/io/mesh_io.h"
#include "hippo/track/refiner.h"
#include "hippo/util/files.h"

namespace hippo {
namespace {

// The demo box from loop16 frame 0: vertices whose normal faces the camera
// were seen (confidence 1), those facing away were invented (0).
TEST(ColourConfidence, DreamerMarksTheUnseenSide) {
  const test::SceneFrame& s = test::DemoLoop16();
  const DreamerResult r = Dream(s.frame, s.mask, DreamerOptions());
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.vertex_confidence.size(), r.mesh.vertices_.size());
  Mesh m = r.mesh;
  m.ComputeVertexNormals();
  double front = 0, back = 0;
  int n_front = 0, n_back = 0;
  for (size_t i = 0; i < m.vertices_.size(); ++i) {
    const Eigen::Vector3d p = r.cam_from_obj * m.vertices_[i];
    const Eigen::Vector3d n = r.cam_from_obj.linear() * m.vertex_normals_[i];
    const double facing = -n.dot(p.normalized());
    if (facing > 0.5) front += r.vertex_confidence[i], ++n_front;
    if (facing < -0.5) back += r.vertex_confidence[i], ++n_back;
  }
  ASSERT_GT(n_front, 100);
  ASSERT_GT(n_back, 100);
  std::cout << "[ measured ] demo box: mean confidence " << front / n_front << " facing the camera, "
            << back / n_back << " facing away\n";
  EXPECT_GT(front / n_front, 0.8);
  EXPECT_LT(back / n_back, 0.1);
}

TEST(ColourConfidence, PlyCarriesItAndReadersSkipIt) {
  const test::SceneFrame& s = test::DemoLoop16();
  const DreamerResult r = Dream(s.frame, s.mask, DreamerOptions());
  ASSERT_TRUE(r.ok());
  const auto dir = test::TempDir("confidence_ply");
  MeshWriteOptions w;
  w.confidence = &r.vertex_confidence;
  WritePly(dir / "m.ply", r.mesh, w);
  EXPECT_NE(ReadTextFile(dir / "m.ply").find("property float confidence"), std::string::npos);
  const Mesh back = ReadMesh(dir / "m.ply");
  EXPECT_EQ(back.vertices_.size(), r.mesh.vertices_.size());
  EXPECT_TRUE(back.HasVertexColors());
  std::vector<float> wrong(3, 1.f);
  w.confidence = &wrong;
  test::ExpectInputErrorContaining([&] { WritePly(dir / "bad.ply", r.mesh, w); }, {"bad.ply", "confidence"});
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.ply"));
}

// Weight 0 on colours marked unseen, everything marked unseen: the
// photometric term adds nothing, so the pose is the depth-only one to the
// bit; all marked seen: the unweighted one (to float rounding: the weight 1
// is interpolated across each triangle).
TEST(ColourConfidence, RefinerWeighsThePhotometricTermByIt) {
  const test::SceneFrame& s = test::DemoLoop16();
  const Eigen::Isometry3d start =
      s.cam_from_model * Eigen::Translation3d(0.004, -0.003, 0.002) * Eigen::AngleAxisd(0.08, Eigen::Vector3d::UnitZ());
  RefineOptions o;
  o.unseen_color_weight = 0;
  const std::vector<float> none(s.model.vertices_.size(), 0.f), all(s.model.vertices_.size(), 1.f);
  const RefineResult unseen = Refiner(s.model, o, none).Refine(s.frame, start, &s.mask);
  const RefineResult seen = Refiner(s.model, o, all).Refine(s.frame, start, &s.mask);
  RefineOptions depth_only = o;
  depth_only.use_color = false;
  const RefineResult no_color = Refiner(s.model, depth_only).Refine(s.frame, start, &s.mask);
  const RefineResult plain = Refiner(s.model, RefineOptions()).Refine(s.frame, start, &s.mask);
  ASSERT_TRUE(unseen.has_pose() && seen.has_pose() && no_color.has_pose() && plain.has_pose());
  EXPECT_TRUE(unseen.cam_from_obj.matrix() == no_color.cam_from_obj.matrix());
  EXPECT_TRUE(seen.cam_from_obj.matrix().isApprox(plain.cam_from_obj.matrix(), 1e-6));
  EXPECT_FALSE(plain.cam_from_obj.matrix() == no_color.cam_from_obj.matrix()) << "colour did nothing here";
}

}  // namespace
}  // namespace hippo
