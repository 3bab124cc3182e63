// The volumetric mesh update (ReplaceMode::kFuse, update/volume_fusion.h):
// where the keyframes looked the surface is what they measured; prior points
// the measured shell encloses, or that lie on the table, leave no surface.
#include <gtest/gtest.h>

#include <open3d/geometry/PointCloud.h>

#include "../dreamer/dreamer_test_util.h"
#include "../test_data.h"
#include "hippo/dreamer/dreamer.h"
#include "hippo/eval/mesh_metrics.h"
#include "hippo/io/mesh_io.h"
#include "hippo/synth/procedural.h"
#include "hippo/synth/synth.h"
#include "hippo/testing/tsdf_baseline.h"
#include "hippo/update/mesh_update.h"
#include "update_test_util.h"

namespace hippo {
namespace {

struct Fixture {
  const test::SceneFrame& s;
  Scene scene;
  DreamerResult d;
  PointCloud prior;  // the dreamer's, object frame
  explicit Fixture(const test::SceneFrame& frame)
      : s(frame),
        scene(Scene::Open(frame.dir)),
        d(Dream(s.frame, s.mask, DreamerOptions())),
        prior(test::PriorInObjectFrame(d)) {}
  std::shared_ptr<const Keyframe> Key(int id, const UpdateOptions& o) const {
    return test::GtKeyframe(scene, id, d, o, id);
  }
  std::vector<std::shared_ptr<const Keyframe>> Keys(const std::vector<int>& ids,
                                                    const UpdateOptions& o) const {
    std::vector<std::shared_ptr<const Keyframe>> k;
    for (int id : ids) k.push_back(Key(id, o));
    return k;
  }
  // Synth's world frame (table plane z = 0) from the GT model's.
  Eigen::Isometry3d WorldFromGtModel() const {
    SynthOptions so;
    so.trajectory.kind = TrajectoryKind::kLoop16;
    return WorldFromModel(s.model, so);
  }
  // The dreamer's object frame from synth's world frame.
  Eigen::Isometry3d ObjFromWorld() const {
    return GtFromPred(s.cam_from_model, d.cam_from_obj).inverse() * WorldFromGtModel().inverse();
  }
};

void AddPoint(PointCloud* c, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  c->points_.push_back(p);
  c->normals_.push_back(n);
  c->colors_.push_back(Eigen::Vector3d::Constant(0.5));
}

// A fin of prior points 6 cm off the box's side, in space the loop16 views
// see to be empty, leaves no surface.
TEST(VolumeFusion, FinInSeenFreeSpaceLeavesNoSurface) {
  Fixture f(test::DemoLoop16());
  ASSERT_TRUE(f.d.ok()) << f.d.message;
  const Eigen::Vector3d lo = f.prior.GetMinBound(), hi = f.prior.GetMaxBound();
  for (int a = 0; a < 20; ++a)
    for (int b = 0; b < 40; ++b)
      AddPoint(&f.prior,
               {hi.x() + 0.06, 0.5 * (lo.y() + hi.y()) - 0.01 + 0.001 * a,
                0.5 * (lo.z() + hi.z()) - 0.02 + 0.001 * b},
               Eigen::Vector3d::UnitX());
  UpdateOptions o;
  ASSERT_EQ(o.mode, ReplaceMode::kFuse);
  const UpdateResult u = UpdateMesh(f.prior, f.Keys({0, 4, 8, 12}, o), o);
  ASSERT_TRUE(u.ok());
  int fin = 0;
  for (const auto& v : u.mesh.vertices_) fin += v.x() > hi.x() + 0.03;
  EXPECT_EQ(fin, 0);
  EXPECT_GT(u.mesh.vertices_.size(), 1000u) << "the box stays";
}

// A prior that lies inside what the keyframes measured (here: a copy of the
// prior shrunk to 60 % across, about the axis through its base's centre,
// outward normals, as a too-thin prior lies inside the measured shell) is
// enclosed: no keyframe can see it to carve it, and it would leave an inner
// wall (the drill's, below). All of it goes; the prior's unseen base, which
// faces no measurement, stays.
TEST(VolumeFusion, PriorInsideTheMeasuredShellGoesTheUnseenBaseStays) {
  Fixture f(test::DemoLoop16());
  ASSERT_TRUE(f.d.ok()) << f.d.message;
  const Eigen::Isometry3d obj_from_world = f.ObjFromWorld();
  const Eigen::Vector3d up = obj_from_world.linear() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d base = obj_from_world * Eigen::Vector3d::Zero();
  const size_t n = f.prior.points_.size();
  double height = 0;
  for (const auto& p : f.prior.points_) height = std::max(height, (p - base).dot(up));
  for (size_t i = 0; i < n; i += 2) {
    const Eigen::Vector3d r = f.prior.points_[i] - base;
    const Eigen::Vector3d along = r.dot(up) * up;
    // The walls: 1 cm and more from the base and the top (the copy's top and
    // base lie on the box's own).
    if (r.dot(up) > 0.01 && r.dot(up) < height - 0.01)
      AddPoint(&f.prior, base + along + 0.6 * (r - along), f.prior.normals_[i]);
  }
  const size_t n_inner = f.prior.points_.size() - n;
  ASSERT_GT(n_inner, 1000u);
  UpdateOptions o;
  const UpdateResult u = UpdateMesh(f.prior, f.Keys({0, 2, 4, 6, 8, 10, 12, 14}, o), o);
  ASSERT_TRUE(u.ok());
  // The cloud holds the measured points, then the kept prior points.
  int inner_kept = 0, base_kept = 0;
  for (size_t i = u.sampled_points; i < u.cloud.points_.size(); ++i) {
    const Eigen::Vector3d w = obj_from_world.inverse() * u.cloud.points_[i];
    const Eigen::Vector3d nw = obj_from_world.linear().transpose() * u.cloud.normals_[i];
    base_kept += w.z() < 0.003 && nw.z() < -0.9;
    for (size_t k = n; k < f.prior.points_.size(); ++k)
      if (u.cloud.points_[i] == f.prior.points_[k]) ++inner_kept;
  }
  std::cout << "[ measured ] inner points kept " << inner_kept << " of " << n_inner
            << "; base points kept " << base_kept << "\n";
  EXPECT_EQ(inner_kept, 0);
  EXPECT_GT(base_kept, 200);
}

// A prior base reaching 3 cm beyond the object along the table (a footprint
// guessed too wide) is seen as table by every view, never as empty space
// (it lies on the table): it goes.
TEST(VolumeFusion, PriorBaseOnTheTableGoes) {
  Fixture f(test::DemoLoop16());
  ASSERT_TRUE(f.d.ok()) << f.d.message;
  const Eigen::Isometry3d obj_from_world = f.ObjFromWorld();
  // A ring 1-3 cm outside the model's footprint, 1 mm above the table.
  const Eigen::Isometry3d world_from_model = f.WorldFromGtModel();
  double r0 = 0;
  for (const auto& v : f.s.model.vertices_) {
    const Eigen::Vector3d w = world_from_model * v;
    r0 = std::max(r0, std::hypot(w.x(), w.y()));
  }
  for (double r = r0 + 0.01; r < r0 + 0.03; r += 0.002)
    for (int a = 0; a < 360; a += 2) {
      const double t = a * M_PI / 180;
      AddPoint(&f.prior, obj_from_world * Eigen::Vector3d(r * std::cos(t), r * std::sin(t), 0.001),
               obj_from_world.linear() * Eigen::Vector3d::UnitZ());
    }
  UpdateOptions o;
  const UpdateResult u = UpdateMesh(f.prior, f.Keys({0, 4, 8, 12}, o), o);
  ASSERT_TRUE(u.ok());
  // No mesh vertex on the ring.
  int on_ring = 0;
  for (const auto& v : u.mesh.vertices_) {
    const Eigen::Vector3d w = obj_from_world.inverse() * v;
    on_ring += std::hypot(w.x(), w.y()) > r0 + 0.012 && w.z() < 0.01;
  }
  EXPECT_EQ(on_ring, 0);
  // No ring point among the kept prior points (the cloud's points after the measured ones).
  int ring_kept = 0;
  for (size_t i = u.sampled_points; i < u.cloud.points_.size(); ++i) {
    const Eigen::Vector3d w = obj_from_world.inverse() * u.cloud.points_[i];
    ring_kept += std::hypot(w.x(), w.y()) > r0 + 0.009 && w.z() < 0.002;
  }
  EXPECT_EQ(ring_kept, 0) << "no ring point is kept";
}

// A part the keyframes measured that stands apart from the body (here a
// 2 x 2 x 4 cm block 3 cm beside the demo box, one model, one mask; a
// handle the grid cuts off at its thin posts is the same case) is a piece
// of the mesh on measured surface: it stays. Keeping the largest piece only
// (fuse_min_piece 1, the rule before) dropped it.
TEST(VolumeFusion, MeasuredPieceApartFromTheBodyStays) {
  Mesh model = MakeDemoObject();
  const Eigen::Vector3d lo = model.GetMinBound(), hi = model.GetMaxBound();
  Mesh block = *Mesh::CreateBox(0.02, 0.02, 0.04);
  block.Translate(Eigen::Vector3d(hi.x() + 0.03, 0.5 * (lo.y() + hi.y()) - 0.01, lo.z()));
  model.triangle_uvs_.clear(), model.textures_.clear(), model.triangle_material_ids_.clear();
  model += block;
  const test::SceneFrame s = test::RenderPaintedLoop16(model, Eigen::Vector3d(0.2, 0.3, 0.4),
                                                       Eigen::Vector3d(3, 4, 3), "fusion_apart");
  Fixture f(s);
  ASSERT_TRUE(f.d.ok()) << f.d.message;
  const Eigen::Isometry3d model_from_obj = GtFromPred(s.cam_from_model, f.d.cam_from_obj);
  auto block_vertices = [&](const Mesh& m) {
    int n = 0;
    for (const auto& v : m.vertices_) n += (model_from_obj * v).x() > hi.x() + 0.025;
    return n;
  };
  int kept[2];
  for (int run = 0; run < 2; ++run) {
    UpdateOptions o;
    if (run == 1) o.fuse_min_piece = 1, o.fuse_piece_support = 0;
    const UpdateResult u = UpdateMesh(f.prior, f.Keys({0, 2, 4, 6, 8, 10, 12, 14}, o), o);
    ASSERT_TRUE(u.ok());
    kept[run] = block_vertices(u.mesh);
  }
  std::cout << "[ measured ] block vertices: " << kept[0] << " (largest piece only: " << kept[1]
            << ")\n";
  EXPECT_GT(kept[0], 100) << "the measured block stays";
  EXPECT_EQ(kept[1], 0) << "the test tells the rules apart";
}

// Keyframes made for another mode hold no pixel classes: a clear error, not
// a mesh made of the prior alone.
TEST(VolumeFusion, KeyframesOfAnotherModeAreAnError) {
  Fixture f(test::DemoLoop16());
  ASSERT_TRUE(f.d.ok()) << f.d.message;
  UpdateOptions carve;
  carve.mode = ReplaceMode::kCarve;
  const auto kfs = f.Keys({0, 4}, carve);
  test::ExpectInputErrorContaining([&] { UpdateMesh(f.prior, kfs, UpdateOptions()); },
                                   {"keyframe 0", "another update mode"});
}

// Issue 19 item 3 on a real model: the power drill (LINEMOD 8), 16 loop16
// views with GT poses. The fused update must come within 1.2x of a
// measurement-only TSDF of the same views (Open3D, 2 mm) and below 3.0;
// kCarve, the mode before, missed both (3.39 against 1.37).
TEST(VolumeFusion, ConvergesToTheMeasurementsOnTheDrill) {
  HIPPO_REQUIRE_SHARED("lm_models/obj_000008.ply");
  const test::SceneFrame s = test::RenderLoop16(
      ReadMesh(test::SharedData() / "lm_models" / "obj_000008.ply"), "fusion_drill");
  Fixture f(s);
  ASSERT_TRUE(f.d.ok()) << f.d.message;
  std::vector<int> ids(16);
  for (int i = 0; i < 16; ++i) ids[i] = i;
  std::vector<RgbdFrame> frames;
  std::vector<MaskImage> masks;
  std::vector<Eigen::Isometry3d> poses;
  for (int id : ids) {
    frames.push_back(f.scene.LoadFrame(id));
    masks.push_back(f.scene.LoadMask(id, 0));
    poses.push_back(test::GtRelative(f.scene, id, f.d.cam_from_obj));
  }
  const double tsdf =
      test::ChamferX1e3(FuseViewsTsdf(frames, masks, poses, 0.002), f.d.cam_from_obj, s);
  // 0: fuse, 1: carve, 2: fuse keeping every piece (no support test).
  double cd[3];
  for (int run = 0; run < 3; ++run) {
    UpdateOptions o;
    o.mode = run == 1 ? ReplaceMode::kCarve : ReplaceMode::kFuse;
    if (run == 2) o.fuse_min_piece = 0, o.fuse_piece_support = 0;
    const UpdateResult u = UpdateMesh(f.prior, f.Keys(ids, o), o);
    ASSERT_TRUE(u.ok());
    cd[run] = test::ChamferX1e3(u.mesh, f.d.cam_from_obj, s);
  }
  std::cout << "[ measured ] CD x1e3 at 16 frames: fuse " << cd[0] << ", carve " << cd[1]
            << ", fuse keeping unmeasured pieces " << cd[2] << ", TSDF " << tsdf << "\n";
  EXPECT_LE(cd[0], 1.2 * tsdf);
  EXPECT_LE(cd[0], 3.0);
  EXPECT_GT(cd[1], 1.2 * tsdf) << "the test tells the modes apart";
  // Measured 2.50: the prior's pieces left beside the body (0 % measured,
  // 13-21 mm off the surface) stay unless the support test drops them.
  EXPECT_GT(cd[2], 1.2 * tsdf) << "the piece support test is what holds the bound";
}

}  // namespace
}  // namespace hippo
