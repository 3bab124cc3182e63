// The hull's symmetry against ground truth: on a rendered bottle (a box
// body with a narrow cap, the shape that misled the fitted axis on the YCB
// mustard bottle) the half turn about the true axis explains the view, and
// an axis placed too near the camera is pushed back to the true depth. On a
// jug seen side-on (handle at one side) only the mirror does, and the shape
// prior takes it for the YCB-V pitcher.
#include "hippo/dreamer/hull_prior.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <iostream>
#include <random>

#include "dreamer_test_util.h"
#include "hippo/dreamer/dreamer.h"
#include "hippo/geometry/distance_transform.h"
#include "hippo/geometry/trusted_planes.h"
#include "hippo/io/mesh_io.h"
#include "hippo/util/error.h"
#include "hippo/util/parallel.h"

namespace hippo {
namespace {

using test::SceneFrame;

// A 6 × 9.5 × 15 cm body with a 2.4 cm wide, 3 cm tall cap on top, coloured
// by position (the renderer needs colours; the hull does not use them).
const SceneFrame& Bottle() {
  static const SceneFrame s = [] {
    Mesh model = *Mesh::CreateBox(0.06, 0.095, 0.15);
    model.Translate(Eigen::Vector3d(-0.03, -0.0475, 0));
    Mesh cap = *Mesh::CreateCylinder(0.012, 0.03, 48, 4);
    cap.Translate(Eigen::Vector3d(0, 0, 0.165));
    model += cap;
    return test::RenderPaintedLoop16(model, {0.4, 0.5, 0.3}, {4, 3, 2}, "hull_bottle");
  }();
  return s;
}

// Dreams `s` with `o`; a mesh is expected. The result and its CD x1e3.
struct DreamCd {
  DreamerResult r;
  double cd = 1e9;
};
DreamCd DreamWithCd(const SceneFrame& s, const DreamerOptions& o) {
  DreamCd d{Dream(s.frame, s.mask, o)};
  EXPECT_EQ(d.r.status, DreamStatus::kOk) << d.r.message;
  if (d.r.ok()) d.cd = test::ChamferX1e3(d.r.mesh, d.r.cam_from_obj, s);
  return d;
}

// Horizontal, away from the camera (as the shape prior pushes).
Eigen::Vector3d Away(const HullGeometry& g) {
  return (Eigen::Vector3d::UnitZ() - g.up * g.up.z()).normalized();
}

// The support plane and the true symmetry axis (camera frame): the body is
// centred on the model's z axis, its base at z = 0.
HullGeometry TrueGeometry(const SceneFrame& s) {
  HullGeometry g;
  g.up = s.cam_from_model.linear() * Eigen::Vector3d::UnitZ();
  g.axis_point = s.cam_from_model * Eigen::Vector3d::Zero();
  g.d = -g.up.dot(g.axis_point);
  g.away = Away(g);
  return g;
}

TEST(HullAxis, HalfTurnAboutTheTrueAxisExplainsTheView) {
  const SceneFrame& s = Bottle();
  const HullGeometry g = TrueGeometry(s);
  const HullOptions o;
  const ViewHull view(s.frame, s.mask, s.mask, g, o);
  ASSERT_GT(view.seen().size(), 1000u);
  const SymmetryCheck at_truth = CheckSymmetry(view, g, o);
  HullGeometry nearer = g;
  nearer.axis_point -= 0.02 * Away(g);
  const SymmetryCheck near = CheckSymmetry(view, nearer, o);
  std::cout << "[ measured ] bottle: half-turn images in front of the view " << at_truth.in_front
            << " at the true axis, " << near.in_front << " with the axis 2 cm nearer; off the "
            << "silhouette " << at_truth.outside << ", " << near.outside << "\n";
  EXPECT_LE(at_truth.in_front, o.axis_push_trigger);
  EXPECT_LE(at_truth.outside, 0.05);
  EXPECT_GT(near.in_front, 0.1);  // a nearer axis throws the images into free space
}

TEST(HullAxis, PushesANearAxisBackToTheTrueDepth) {
  const SceneFrame& s = Bottle();
  const HullGeometry truth = TrueGeometry(s);
  const HullOptions o;
  const ViewHull view(s.frame, s.mask, s.mask, truth, o);
  const Eigen::Vector3d away = Away(truth);
  for (const double offset : {0.01, 0.02, 0.03}) {
    HullGeometry g = truth;
    g.axis_point -= offset * away;
    const AxisPush p = PushAxisBack(view, g, 0.06, o);
    const double error = (p.axis_point - truth.axis_point).dot(away);
    std::cout << "[ measured ] bottle, axis " << offset * 1e3 << " mm too near: pushed "
              << p.push_m * 1e3 << " mm, left " << error * 1e3 << " mm off, in front "
              << p.start.in_front << " -> " << p.check.in_front << "\n";
    EXPECT_NEAR(error, 0.0, 0.005) << "offset " << offset;
    EXPECT_LE(p.check.in_front, o.axis_push_target);
  }
  // At the true axis nothing moves.
  EXPECT_EQ(PushAxisBack(view, truth, 0.06, o).push_m, 0.0);
}

// A 14 cm tall can (10 cm across) with a C-shaped handle reaching 4 cm out
// along +y, centred on the plane x = 0. loop16 frame 0 looks along -x, so the
// handle is at the side: the mirror through x = 0 maps the jug onto itself,
// the half turn throws the handle to the empty side.
const SceneFrame& Jug() {
  static const SceneFrame s = [] {
    Mesh model = *Mesh::CreateCylinder(0.05, 0.14, 64, 6);
    model.Translate(Eigen::Vector3d(0, 0, 0.07));
    auto add_box = [&](double sx, double sy, double sz, const Eigen::Vector3d& lo) {
      Mesh b = *Mesh::CreateBox(sx, sy, sz);
      b.Translate(lo);
      model += b;
    };
    add_box(0.015, 0.015, 0.09, Eigen::Vector3d(-0.0075, 0.075, 0.025));  // the grip
    add_box(0.015, 0.03, 0.015, Eigen::Vector3d(-0.0075, 0.045, 0.1));    // upper arm
    add_box(0.015, 0.03, 0.015, Eigen::Vector3d(-0.0075, 0.045, 0.025));  // lower arm
    return test::RenderPaintedLoop16(model, {0.3, 0.5, 0.3}, {3, 2, 2}, "hull_jug");
  }();
  return s;
}

TEST(HullMirror, OnlyTheMirrorExplainsAJugSeenSideOn) {
  const SceneFrame& s = Jug();
  const HullGeometry half = TrueGeometry(s);
  HullGeometry mirror = half;
  mirror.mirror = true;
  const HullOptions o;
  const ViewHull view(s.frame, s.mask, s.mask, half, o);
  const SymmetryCheck ch = CheckSymmetry(view, half, o), cm = CheckSymmetry(view, mirror, o);
  std::cout << "[ measured ] jug: images in front / off the silhouette: half turn " << ch.in_front
            << " / " << ch.outside << ", mirror " << cm.in_front << " / " << cm.outside << "\n";
  EXPECT_LE(cm.in_front, o.axis_push_trigger);
  EXPECT_LE(cm.outside, 0.02);
  EXPECT_GT(ch.outside, o.axis_push_max_outside);  // the handle's image lands on empty table
  // The symmetries' linear parts, read off Image(): a reflection (det -1)
  // and a rotation (det +1), both involutions that keep `up`.
  for (const HullGeometry* g : std::initializer_list<const HullGeometry*>{&half, &mirror}) {
    Eigen::Matrix3d S;
    for (int k = 0; k < 3; ++k)
      S.col(k) = g->Image(g->axis_point + Eigen::Vector3d::Unit(k)) - g->Image(g->axis_point);
    EXPECT_NEAR((S * S - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
    EXPECT_NEAR((S * g->up - g->up).norm(), 0.0, 1e-12);
    EXPECT_NEAR(S.determinant(), g->mirror ? -1.0 : 1.0, 1e-12);
    EXPECT_NEAR((S * g->away + g->away).norm(), 0.0, 1e-12);  // both send the view's way back
  }
}

// The hull's colours come from trusted object pixels only: marching cubes
// blends the voxels on both sides of the surface, and a voxel just outside
// the silhouette used to take the background's colour (seen as
// table-coloured streaks down the sides). Every vertex colour must be near
// some colour of the object's own pixels.
TEST(HullColour, ComesFromTheObjectOnly) {
  const SceneFrame& s = Jug();
  HullGeometry g = TrueGeometry(s);
  g.mirror = true;
  g.lo = s.cam_from_model * Eigen::Vector3d(-0.06, -0.06, 0) - Eigen::Vector3d::Constant(0.03);
  g.hi = s.cam_from_model * Eigen::Vector3d(0.06, 0.1, 0.15) + Eigen::Vector3d::Constant(0.03);
  for (int i = 0; i < 3; ++i)
    if (g.lo[i] > g.hi[i]) std::swap(g.lo[i], g.hi[i]);
  const HullOptions o;
  // Trusted depth on the mask eroded by 3 px, as the dreamer's cleaned mask
  // is eroded: the rim and the band outside take their colour from further in.
  const Image<float> sd = SignedDistancePx(s.mask);
  MaskImage eroded(s.mask.width, s.mask.height, 1, 0);
  for (size_t i = 0; i < eroded.data.size(); ++i) eroded.data[i] = sd.data[i] < -3 ? 255 : 0;
  const ViewHull view(s.frame, s.mask, eroded, g, o);
  const Mesh mesh = SymmetricHullMesh(view, g, o);
  ASSERT_GT(mesh.vertices_.size(), 1000u);
  ASSERT_EQ(mesh.vertex_colors_.size(), mesh.vertices_.size());
  // The object's colours: its masked pixels, eroded by two pixels (the
  // renderer's own rim blends too).
  std::vector<Eigen::Vector3d> object;
  for (int v = 0; v < s.mask.height; v += 2)
    for (int u = 0; u < s.mask.width; u += 2)
      if (sd.at(u, v) < -2)
        object.push_back(Eigen::Vector3d(s.frame.color.at(u, v, 0), s.frame.color.at(u, v, 1),
                                         s.frame.color.at(u, v, 2)) /
                         255.0);
  ASSERT_GT(object.size(), 500u);
  int far = 0;
  for (const Eigen::Vector3d& c : mesh.vertex_colors_) {
    double best = 1e9;
    for (const Eigen::Vector3d& q : object) best = std::min(best, (c - q).norm());
    far += best > 0.1;
  }
  const double share = double(far) / mesh.vertices_.size();
  std::cout << "[ measured ] jug hull: " << share * 100
            << " % of the vertices are coloured unlike any object pixel\n";
  EXPECT_LT(share, 0.001);  // 12.5 % from the own pixels, 0.5 % with the 6 px search alone

  // The grid is filled in parallel slabs: one thread gives the same mesh.
  Mesh serial;
  {
    const SerialOpenMpScope one_thread;
    serial = SymmetricHullMesh(view, g, o);
  }
  ASSERT_EQ(serial.vertices_.size(), mesh.vertices_.size());
  for (size_t i = 0; i < mesh.vertices_.size(); ++i) {
    ASSERT_EQ(serial.vertices_[i], mesh.vertices_[i]) << "vertex " << i;
    ASSERT_EQ(serial.vertex_colors_[i], mesh.vertex_colors_[i]) << "vertex " << i;
  }
}

// The YCB-V pitcher (BOP model 11) in loop16 frame 0: the handle is at the
// side. The automatic back must come out as good as the better of the half
// turn and the mirror (each pushed back as far as the view asks) and beat the
// columns. Before the axis push ignored images in front of filled-in bounds
// at occluding edges (ViewHull::Measured), no depth of the half turn's axis
// explained the view and the mirror was taken (CD 9.0; the half turn 74.7);
// now the half turn, pushed 35 mm, explains it and gives 7.2.
TEST(HullMirror, PitcherSeenSideOnTakesTheBetterSymmetry) {
  HIPPO_REQUIRE_SHARED("ycbv_models/obj_000011.ply");
  static const SceneFrame s = test::RenderLoop16(
      ReadMesh(test::SharedData() / "ycbv_models" / "obj_000011.ply"), "hull_pitcher_loop16");
  const DreamerResult r = Dream(s.frame, s.mask, DreamerOptions());
  ASSERT_EQ(r.status, DreamStatus::kOk) << r.message;
  DreamerOptions half, mirror, columns;
  half.prior.hull.back = HullBack::kHalfTurn;
  mirror.prior.hull.back = HullBack::kMirror;
  columns.prior.hull.back = HullBack::kColumns;
  const DreamerResult rh = Dream(s.frame, s.mask, half), rm = Dream(s.frame, s.mask, mirror),
                      rc = Dream(s.frame, s.mask, columns);
  ASSERT_EQ(rh.status, DreamStatus::kOk) << rh.message;
  ASSERT_EQ(rm.status, DreamStatus::kOk) << rm.message;
  ASSERT_EQ(rc.status, DreamStatus::kOk) << rc.message;
  const double cd = test::ChamferX1e3(r.mesh, r.cam_from_obj, s),
               cd_half = test::ChamferX1e3(rh.mesh, rh.cam_from_obj, s),
               cd_mirror = test::ChamferX1e3(rm.mesh, rm.cam_from_obj, s),
               cd_columns = test::ChamferX1e3(rc.mesh, rc.cam_from_obj, s);
  std::cout << "[ measured ] pitcher frame 0: CD x1e3 " << cd << " (" << ToString(r.hull_back)
            << ", axis pushed " << r.axis_push_m * 1e3 << " mm), " << cd_half
            << " with the half turn, " << cd_mirror << " with the mirror, " << cd_columns
            << " with the columns\n";
  EXPECT_LT(cd, 10.0);
  EXPECT_LE(cd, 1.05 * std::min(cd_half, cd_mirror));
  EXPECT_LT(cd, cd_columns);
}

// The rim's depth bound: a plane through the trusted depths nearby, in O(1)
// per window. Exact on a plane (also extrapolated off the trusted pixels),
// and the least-squares plane of the window on any depth (against a direct
// fit of the same pixels).
TEST(HullRim, TrustedPlanesFitTheWindow) {
  const int w = 40, h = 30;
  DepthImage depth(w, h, 1, 0.f);
  MaskImage trusted(w, h, 1, 0);
  auto plane = [](int u, int v) { return 0.5 + 0.004 * u - 0.0025 * v; };
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      depth.at(u, v) = float(plane(u, v));
      trusted.at(u, v) = (u - 20) * (u - 20) + (v - 15) * (v - 15) < 100 ? 255 : 0;
    }
  const TrustedPlanes planes(depth, trusted);
  for (const auto& [u, v] : std::vector<std::pair<int, int>>{{20, 15}, {30, 15}, {31, 24}, {8, 9}})
    EXPECT_NEAR(planes.DepthAt(u, v, 6, 0.5, 1.0), plane(u, v), 1e-5) << u << "," << v;
  EXPECT_EQ(planes.DepthAt(2, 2, 3, 0.7, 1.0), 0.7);  // no trusted pixel near: the fallback
  EXPECT_NEAR(planes.DepthAt(30, 15, 6, 0.5, 0.01), 0.51, 1e-9);  // clamped to the step

  // Any depth, any holes: the least-squares plane of the window's pixels.
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> z(0.4f, 0.9f);
  for (auto& d : depth.data) d = z(rng);
  for (auto& t : trusted.data) t = rng() % 3 ? 255 : 0;
  depth.at(5, 5) = 0;  // no depth: never trusted
  const TrustedPlanes noisy(depth, trusted);
  for (const auto& [u, v] : std::vector<std::pair<int, int>>{{5, 5}, {0, 0}, {39, 29}, {17, 11}}) {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (int vv = std::max(0, v - 4); vv <= std::min(h - 1, v + 4); ++vv)
      for (int uu = std::max(0, u - 4); uu <= std::min(w - 1, u + 4); ++uu) {
        if (!trusted.at(uu, vv) || depth.at(uu, vv) <= 0) continue;
        const Eigen::Vector3d q(1, uu - u, vv - v);
        A += q * q.transpose(), b += q * double(depth.at(uu, vv));
      }
    EXPECT_NEAR(noisy.DepthAt(u, v, 4, 0.6, 1.0), A.ldlt().solve(b)(0), 1e-6) << u << "," << v;
  }
  // Tables over a box: the same planes for windows inside it; nothing
  // outside it counts.
  const TrustedPlanes boxed(depth, trusted, 10, 5, 30, 25);
  for (const auto& [u, v] : std::vector<std::pair<int, int>>{{15, 10}, {20, 20}, {25, 12}})
    EXPECT_NEAR(boxed.DepthAt(u, v, 4, 0.6, 1.0), noisy.DepthAt(u, v, 4, 0.6, 1.0), 1e-9);
  EXPECT_EQ(boxed.DepthAt(2, 2, 3, 0.7, 1.0), 0.7);
  // A window across the box's edge fits the pixels inside the box only, and a
  // box reaching off the image (as ViewHull passes) is clipped to it.
  MaskImage inside(w, h, 1, 0);
  for (int v = 5; v < 25; ++v)
    for (int u = 10; u < 30; ++u) inside.at(u, v) = trusted.at(u, v);
  const TrustedPlanes clipped(depth, inside), off_image(depth, trusted, -5, -5, 60, 50);
  for (const auto& [u, v] : std::vector<std::pair<int, int>>{{11, 6}, {29, 24}, {10, 15}})
    EXPECT_NEAR(boxed.DepthAt(u, v, 4, 0.6, 1.0), clipped.DepthAt(u, v, 4, 0.6, 1.0), 1e-9);
  for (const auto& [u, v] : std::vector<std::pair<int, int>>{{0, 0}, {39, 29}, {17, 11}})
    EXPECT_NEAR(off_image.DepthAt(u, v, 4, 0.6, 1.0), noisy.DepthAt(u, v, 4, 0.6, 1.0), 1e-9);
}

// A box turned 35° to the view, its depth trusted only on the mask eroded
// by 3 px (as the dreamer erodes): with the nearest trusted depth copied to
// the rim, the bound sits in front of the faces that recede towards the rim
// and the hull grows a lip beyond them; the extrapolated plane keeps the
// hull on the box.
TEST(HullRim, SeenFacesStayOnATurnedBox) {
  static const SceneFrame s = [] {
    Mesh model = *Mesh::CreateBox(0.06, 0.095, 0.12);
    model.Translate(Eigen::Vector3d(-0.03, -0.0475, 0));
    model.Rotate(Eigen::AngleAxisd(35 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                 Eigen::Vector3d::Zero());
    return test::RenderPaintedLoop16(model, {0.4, 0.5, 0.3}, {4, 3, 2}, "hull_turned_box");
  }();
  HullGeometry g = TrueGeometry(s);
  g.lo = s.cam_from_model * Eigen::Vector3d(-0.08, -0.08, 0) - Eigen::Vector3d::Constant(0.02);
  g.hi = s.cam_from_model * Eigen::Vector3d(0.08, 0.08, 0.13) + Eigen::Vector3d::Constant(0.02);
  for (int i = 0; i < 3; ++i)
    if (g.lo[i] > g.hi[i]) std::swap(g.lo[i], g.hi[i]);
  const Image<float> sd = SignedDistancePx(s.mask);
  MaskImage eroded(s.mask.width, s.mask.height, 1, 0);
  for (size_t i = 0; i < eroded.data.size(); ++i) eroded.data[i] = sd.data[i] < -3 ? 255 : 0;
  // How far the hull reaches beyond the box's seen faces [m]: the 99th
  // percentile, over the vertices nearest a face the camera sees, of their
  // distance outside that face (box frame). The unseen faces' offset is the
  // mirror tolerance's, not the rim's. And whether it carves them: the 99th
  // percentile of the distance from points on the seen faces to the hull's
  // nearest vertex.
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(-35 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d half(0.03, 0.0475, 0.06), centre(0, 0, 0.06);
  const Eigen::Vector3d camera = turn * (s.cam_from_model.inverse().translation()) - centre;
  auto seen_face = [&](int k, double sign) { return sign * camera[k] > half[k]; };
  std::vector<Eigen::Vector3d> on_faces;  // box frame
  for (int k = 0; k < 3; ++k)
    for (const double sign : {-1.0, 1.0}) {
      if (!seen_face(k, sign)) continue;
      for (int i = 1; i < 20; ++i)
        for (int j = 1; j < 20; ++j) {
          Eigen::Vector3d q;
          q[k] = sign * half[k];
          q[(k + 1) % 3] = half[(k + 1) % 3] * (i / 10.0 - 1);
          q[(k + 2) % 3] = half[(k + 2) % 3] * (j / 10.0 - 1);
          on_faces.push_back(q);
        }
    }
  auto p99 = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() * 99 / 100, v.end());
    return v[v.size() * 99 / 100];
  };
  struct Reach {
    double beyond, carved;
  };
  auto measure = [&](const HullOptions& o) {
    const ViewHull view(s.frame, s.mask, eroded, g, o);
    const Mesh mesh = SymmetricHullMesh(view, g, o);
    std::vector<double> out, gap;
    std::vector<Eigen::Vector3d> box_vertices;
    for (const auto& X : mesh.vertices_) {
      const Eigen::Vector3d q = turn * (s.cam_from_model.inverse() * X) - centre;
      box_vertices.push_back(q);
      int k;
      (q.cwiseAbs() - half).maxCoeff(&k);  // the face the vertex is nearest
      const double sign = q[k] > 0 ? 1 : -1;
      if (seen_face(k, sign)) out.push_back(std::max(0.0, sign * q[k] - half[k]));
    }
    EXPECT_GT(out.size(), 1000u);
    for (const auto& q : on_faces) {
      double best = 1e9;
      for (const auto& b : box_vertices) best = std::min(best, (b - q).squaredNorm());
      gap.push_back(std::sqrt(best));
    }
    return Reach{p99(out), p99(gap)};
  };
  HullOptions nearest;
  nearest.rim_extrapolate_px = 0;
  const Reach with_plane = measure(HullOptions()), with_nearest = measure(nearest);
  std::cout << "[ measured ] turned box, 99th percentile beyond the seen faces: "
            << with_plane.beyond * 1e3 << " mm with the rim's plane, " << with_nearest.beyond * 1e3
            << " mm with its nearest depth; seen faces to the hull: " << with_plane.carved * 1e3
            << ", " << with_nearest.carved * 1e3 << " mm\n";
  EXPECT_LT(with_plane.beyond, 0.002);
  EXPECT_LT(with_plane.beyond, 0.7 * with_nearest.beyond);
  EXPECT_LT(with_plane.carved, with_nearest.carved + 0.0005);  // the plane carves nothing off
}

// A box whose large faces stand 6 degrees off square to the table (a
// parallelepiped: its top stays level), as the real YCB-V gelatin box's
// large seen face stands 4 degrees off. The half turn mirrors that tilt and
// builds a wedge; the central inversion maps each face onto its parallel
// opposite, and the shape prior takes it.
TEST(HullInversion, ShapePriorTakesItForASkewedBox) {
  static const SceneFrame s = [] {
    Mesh model = *Mesh::CreateBox(0.04, 0.09, 0.12, /*create_uv_map=*/false);
    model.Translate(Eigen::Vector3d(-0.02, -0.045, 0));
    for (auto& v : model.vertices_) v.x() += std::tan(6 * M_PI / 180) * (v.z() - 0.06);
    model.Rotate(Eigen::AngleAxisd(30 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                 Eigen::Vector3d::Zero());
    return test::RenderPaintedLoop16(model, {0.4, 0.5, 0.3}, {4, 3, 2}, "hull_skewed_box");
  }();
  DreamerOptions half;
  half.prior.hull.back = HullBack::kHalfTurn;
  const DreamCd d = DreamWithCd(s, DreamerOptions()), dh = DreamWithCd(s, half);
  const DreamerResult& r = d.r;
  const double cd = d.cd, cd_half = dh.cd;
  std::cout << "[ measured ] skewed box frame 0: CD x1e3 " << cd << " (" << ToString(r.hull_back)
            << "), " << cd_half << " with the half turn\n";
  EXPECT_STREQ(ToString(r.hull_back), "inversion");
  EXPECT_LT(cd, 0.7 * cd_half);
  // result.json's back_contradicted: the inversion was taken within
  // invert_slack of the half turn's share of contradicting images.
  ASSERT_TRUE(r.back_contradicted.count("half_turn") && r.back_contradicted.count("inversion"));
  EXPECT_LE(r.back_contradicted.at("inversion"),
            r.back_contradicted.at("half_turn") + HullOptions().invert_slack);
  // The bottle's cap is not a box's: under the inversion the body's bottom
  // lands beside the cap, off the silhouette, and the half turn stays.
  const SceneFrame& b = Bottle();
  const DreamerResult rb = Dream(b.frame, b.mask, DreamerOptions());
  ASSERT_EQ(rb.status, DreamStatus::kOk) << rb.message;
  EXPECT_EQ(rb.footprint, Footprint::kRect);  // so the inversion was tried
  EXPECT_STREQ(ToString(rb.hull_back), "half_turn");
  // The inversion is an involution that sends a height h to height - h.
  HullGeometry g = TrueGeometry(s);
  g.invert = true;
  g.height = 0.12;
  const Eigen::Vector3d X = g.axis_point + 0.03 * g.up + 0.01 * g.away;
  EXPECT_NEAR((g.Image(g.Image(X)) - X).norm(), 0.0, 1e-12);
  EXPECT_NEAR(g.up.dot(g.Image(X) - g.axis_point), 0.09, 1e-12);
  EXPECT_NEAR((g.Image(X) - g.axis_point - 0.09 * g.up + 0.01 * g.away).norm(), 0.0, 1e-12);
}

// `model` laid on its side (synth --pose side), seen side-on (azimuths 0°
// and 180°) from 15°, 35° and 60°, with noise: six views, rendered once into
// the TempDir `name`.
std::filesystem::path SideOnLyingViews(const Mesh& model, const std::string& name) {
  SynthOptions so;
  so.pose = "side";
  so.trajectory.kind = TrajectoryKind::kViews;
  so.trajectory.view_azimuths = 2;
  so.trajectory.view_elevations_deg = {15, 35, 60};
  so.depth_noise.enabled = true;
  so.color_noise.enabled = true;
  const auto dir = test::TempDir(name) / "scene";
  if (!std::filesystem::exists(dir / "scene_gt.json")) SynthesizeScene(model, so, dir);
  return dir;
}

// A geometry-only model of `../shared/data` (`path` under it), painted with
// the procedural texture.
Mesh PaintedShared(const char* path) {
  Mesh model = ReadMesh(test::SharedData() / path);
  PaintProcedural(&model);
  return model;
}

// A can lying on its side, painted, seen side-on (azimuths 0° and 180°)
// from 15°, 35° and 60°. Its seen side is a circular arc resting on the
// table, so the hull builds the solid of revolution about the lying axis
// (HullOptions::lying_round_tol); the half turns leave the section a few
// millimetres out of round (measured on the sweep's lying tomato cans: the
// vertical half turn 27-35 mm for a 33 mm radius, the lying half turn
// 33-40 mm), and a tracked can then turns with the camera (issue 18).
TEST(HullLying, RoundSectionTakesTheSolidOfRevolution) {
  constexpr double kRadius = 0.033, kLength = 0.10;
  Mesh model = *Mesh::CreateCylinder(kRadius, kLength, 96, 12);
  model.Translate(Eigen::Vector3d(0, 0, 0.5 * kLength));
  PaintProcedural(&model, 5);
  model.ComputeVertexNormals();
  const auto dir = SideOnLyingViews(model, "hull_lying_round_can");
  // The dreamed section's radius about the can's axis (model z) in its
  // middle, 5th and 95th percentile over the vertices there.
  auto section = [&](const SceneFrame& s, const DreamerResult& r) {
    const Eigen::Isometry3d model_from_obj = s.cam_from_model.inverse() * r.cam_from_obj;
    std::vector<double> radius;
    for (const auto& v : r.mesh.vertices_) {
      const Eigen::Vector3d m = model_from_obj * v;
      if (std::abs(m.z() - 0.5 * kLength) < 0.3 * kLength) radius.push_back(m.head<2>().norm());
    }
    std::sort(radius.begin(), radius.end());
    return radius.empty() ? std::pair(0.0, 0.0)
                          : std::pair(radius[radius.size() / 20], radius[radius.size() * 19 / 20]);
  };
  DreamerOptions off;
  off.prior.hull.lying_round_tol = 0;  // never round: the half turns only
  int revolution = 0, round = 0, round_off = 0;
  for (int k = 0; k < 6; ++k) {
    const SceneFrame s = test::LoadSceneFrame(dir, model, k);
    const DreamCd d = DreamWithCd(s, DreamerOptions()), d0 = DreamWithCd(s, off);
    const auto [lo, hi] = section(s, d.r);
    const auto [lo0, hi0] = section(s, d0.r);
    std::cout << "[ measured ] can lying, view " << k << ": " << ToString(d.r.hull_back)
              << ", CD x1e3 " << d.cd << ", section " << lo * 1e3 << "-" << hi * 1e3
              << " mm; without: " << ToString(d0.r.hull_back) << ", " << d0.cd << ", " << lo0 * 1e3
              << "-" << hi0 * 1e3 << " mm (true " << kRadius * 1e3 << ")\n";
    revolution += d.r.hull_back == BuiltBack::kLyingRevolution;
    auto is_round = [&](double a, double b) { return a > 0.92 * kRadius && b < 1.08 * kRadius; };
    round += is_round(lo, hi);
    round_off += is_round(lo0, hi0);
    EXPECT_NE(d0.r.hull_back, BuiltBack::kLyingRevolution);
  }
  EXPECT_GE(revolution, 5);
  EXPECT_GE(round, 5);
  EXPECT_LE(round_off, 2);  // the half turns are what left it out of round
}

// A bottle lying on its side: the YCB mustard bottle (YCB 006, tuning half)
// on its broad face, seen side-on (azimuths 0° and 180°) from 15°, 35° and
// 60°. Its symmetry is the half turn about its long, horizontal axis
// (HullGeometry::lying), which keeps the cap at its own end; the vertical
// half turn throws the cap onto the base, and the mirror and the inversion
// that took its place built a wrong back (measured on this scene: CD 13-27 at
// five of these six views before the lying half turn, 0.6-3.8 with it).
TEST(HullLying, ShapePriorTakesItForALyingBottle) {
  HIPPO_REQUIRE_SHARED("ycb_textured/006_mustard_bottle");
  Mesh model = ReadMesh(test::SharedData() /
                        "ycb_textured/006_mustard_bottle/006_mustard_bottle_textured.obj");
  const auto dir = SideOnLyingViews(model, "hull_lying_mustard");
  DreamerOptions without;
  without.prior.hull.lying_min_aspect = 1e9;  // never plausible: off
  int lying = 0, better = 0;
  for (int k = 0; k < 6; ++k) {
    const SceneFrame s = test::LoadSceneFrame(dir, model, k);
    const DreamCd d = DreamWithCd(s, DreamerOptions()), d0 = DreamWithCd(s, without);
    const DreamerResult &r = d.r, &r0 = d0.r;
    const double cd = d.cd, cd0 = d0.cd;
    std::cout << "[ measured ] mustard lying, view " << k << ": CD x1e3 " << cd << " ("
              << ToString(r.hull_back) << "), " << cd0 << " without the lying half turn ("
              << ToString(r0.hull_back) << ")\n";
    // Measured 0.6-3.8 where the lying half turn is built; from 60° above,
    // side-on, the columns may keep more of what was seen (5.6).
    EXPECT_LT(cd, 6.0) << "view " << k;
    // Taken at most a percentage point worse than the choice before it
    // (lying_tie_aspect), every share in [0, 1].
    for (const auto& [back, share] : r.back_contradicted)
      EXPECT_TRUE(share >= 0 && share <= 1) << back;
    if (r.hull_back == BuiltBack::kLying)
      EXPECT_LE(r.back_contradicted.at("lying"), r.back_contradicted.at("half_turn") + 0.01);
    lying += r.hull_back == BuiltBack::kLying;
    better += cd < 0.5 * cd0;
  }
  EXPECT_GE(lying, 4);
  EXPECT_GE(better, 4);
  // The lying half turn is an involution with det +1 that keeps its axis,
  // turns `up` over and sends a height h to `height` - h.
  HullGeometry g;
  g.up = Eigen::Vector3d(0, -1, 0);
  g.d = 0.1;
  g.axis_point = Eigen::Vector3d(0.02, 0.1, 0.5);
  g.axis_dir = Eigen::Vector3d(1, 0, 1).normalized();
  g.away = g.up.cross(g.axis_dir);
  g.lying = true;
  g.height = 0.06;
  Eigen::Matrix3d S;
  for (int k = 0; k < 3; ++k)
    S.col(k) = g.Image(g.axis_point + Eigen::Vector3d::Unit(k)) - g.Image(g.axis_point);
  EXPECT_NEAR((S * S - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(S.determinant(), 1.0, 1e-12);
  EXPECT_NEAR((S * g.axis_dir - g.axis_dir).norm(), 0.0, 1e-12);
  EXPECT_NEAR((S * g.up + g.up).norm(), 0.0, 1e-12);
  const Eigen::Vector3d X = g.axis_point + 0.01 * g.up + 0.02 * g.away + 0.03 * g.axis_dir;
  EXPECT_NEAR(
      (g.Image(X) - (g.axis_point + 0.05 * g.up - 0.02 * g.away + 0.03 * g.axis_dir)).norm(), 0.0,
      1e-12);
  HullOptions o;
  o.lying_if_better = 1.5;
  EXPECT_THROW(o.Check(), InputError);
  EXPECT_EQ(HullBackFromString("lying"), HullBack::kLying);
  EXPECT_STREQ(ToString(BuiltBack::kLying), "lying");
  // A lying half turn without a height is refused, not built.
  const SceneFrame& b = Bottle();
  HullGeometry flat = TrueGeometry(b);
  flat.lying = true;
  flat.axis_dir = flat.up.unitOrthogonal();
  const ViewHull view(b.frame, b.mask, b.mask, flat, HullOptions());
  EXPECT_THROW(CheckSymmetry(view, flat, HullOptions()), InputError);
}

// A short object lying down: the LINEMOD hole puncher (LM 12, tuning half)
// on its side, seen on its long face (azimuth 0°) from 15°, 35° and 60°. Its
// footprint's long side is 0.95-0.97 times its height, under the 1.2 that
// lying_min_aspect was before: the vertical half turn threw its handle onto
// the table side, CD up to 93 (and model-free tracking of it lost the turn,
// ADD AUC 55-60). Its seen top is not flat (heights spread over 15-70 mm),
// so the rule that keeps an upright box upright (lying_flat_top_upright)
// does not bar it.
TEST(HullLying, ShortLyingShapeTakesIt) {
  HIPPO_REQUIRE_SHARED("lm_models/obj_000012.ply");
  const Mesh model = PaintedShared("lm_models/obj_000012.ply");
  const auto dir = SideOnLyingViews(model, "hull_lying_puncher");
  DreamerOptions before;
  before.prior.hull.lying_min_aspect = 1.2;
  int lying = 0;
  double worst = 0, worst_before = 0;
  for (const int k : {0, 2, 4}) {
    const SceneFrame s = test::LoadSceneFrame(dir, model, k);
    const DreamCd d = DreamWithCd(s, DreamerOptions()), d0 = DreamWithCd(s, before);
    std::cout << "[ measured ] hole puncher lying, view " << k << ": CD x1e3 " << d.cd << " ("
              << ToString(d.r.hull_back) << "), " << d0.cd << " at aspect 1.2 ("
              << ToString(d0.r.hull_back) << ")\n";
    lying += d.r.hull_back == BuiltBack::kLying;
    worst = std::max(worst, d.cd), worst_before = std::max(worst_before, d0.cd);
  }
  EXPECT_GE(lying, 2);
  EXPECT_LT(worst, 40.0);         // measured 25.9-29.7 (the lying half turn at all three)
  EXPECT_GT(worst_before, 60.0);  // measured 24.0-84.7: the aspect is what fixed it
}

// A banana (YCB-V 10, tuning half) turned onto its side (synth --pose side:
// it stands on its curve), seen side-on from 15°, 35° and 60°. No symmetry
// explains the view (on the sweep 20-46 % of the images contradict it), and the
// columns keep only the seen shell, a third of its thickness: CD 7-81. The
// tube (HullOptions::tube_if_wrong) gives each part of the silhouette a
// round section as deep as the widest disc that covers it is wide.
TEST(HullTube, BananaOnItsSideIsRound) {
  HIPPO_REQUIRE_SHARED("ycbv_models/obj_000010.ply");
  const Mesh model = PaintedShared("ycbv_models/obj_000010.ply");
  const auto dir = SideOnLyingViews(model, "hull_tube_banana");
  DreamerOptions off;
  off.prior.hull.tube_if_wrong = 1;  // never
  int tube = 0, better = 0;
  for (int k = 0; k < 6; ++k) {
    const SceneFrame s = test::LoadSceneFrame(dir, model, k);
    const DreamCd d = DreamWithCd(s, DreamerOptions()), d0 = DreamWithCd(s, off);
    std::cout << "[ measured ] banana on its side, view " << k << ": CD x1e3 " << d.cd << " ("
              << ToString(d.r.hull_back) << "), " << d0.cd << " without the tube ("
              << ToString(d0.r.hull_back) << ")\n";
    tube += d.r.hull_back == BuiltBack::kTube;
    // Measured 0.50-0.64 from 15° and 35°, without: 7.5-82. From 60° the
    // columns are kept (12.6-15.8), as the rule against them decides.
    if (d.r.hull_back == BuiltBack::kTube) EXPECT_LT(d.cd, 5.0) << "view " << k;
    better += d.cd < 0.5 * d0.cd;
    EXPECT_NE(d0.r.hull_back, BuiltBack::kTube);
  }
  EXPECT_GE(tube, 4);
  EXPECT_GE(better, 4);  // the tube is what fixed it
  HullOptions o;
  o.tube_if_wrong = 1.5;
  EXPECT_THROW(o.Check(), InputError);
  EXPECT_EQ(HullBackFromString("tube"), HullBack::kTube);
  EXPECT_STREQ(ToString(BuiltBack::kTube), "tube");
}

TEST(HullAxis, BadPushOptionsThrow) {
  HullOptions o;
  o.axis_push_step_m = 0;
  EXPECT_THROW(o.Check(), InputError);
  o = HullOptions();
  o.axis_push_target = 1.5;
  EXPECT_THROW(o.Check(), InputError);
  o = HullOptions();
  o.mirror_if_better = -0.1;
  EXPECT_THROW(o.Check(), InputError);
  o = HullOptions();
  o.rim_extrapolate_px = -1;
  EXPECT_THROW(o.Check(), InputError);
  o = HullOptions();
  o.invert_slack = -0.01;
  EXPECT_THROW(o.Check(), InputError);
  EXPECT_EQ(HullBackFromString("inversion"), HullBack::kInversion);
  EXPECT_THROW(HullBackFromString("upside-down"), InputError);
}

}  // namespace
}  // namespace hippo
