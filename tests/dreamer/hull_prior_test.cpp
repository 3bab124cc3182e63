// The hull's symmetry axis against ground truth: on a rendered bottle (a box
// body with a narrow cap, the shape that misled the fitted axis on the YCB
// mustard bottle) the half turn about the true axis explains the view, and
// an axis placed too near the camera is pushed back to the true depth.
#include "hippo/dreamer/hull_prior.h"

#include <gtest/gtest.h>

#include <iostream>

#include "dreamer_test_util.h"
#include "hippo/util/error.h"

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
    model.vertex_colors_.clear();
    for (const auto& v : model.vertices_)
      model.vertex_colors_.push_back(
          Eigen::Vector3d(0.4 + 4 * std::abs(v.x()), 0.5 + 3 * v.y(), 0.3 + 2 * v.z()));
    model.ComputeVertexNormals();
    return test::RenderLoop16(model, "hull_bottle");
  }();
  return s;
}

// The support plane and the true symmetry axis (camera frame): the body is
// centred on the model's z axis, its base at z = 0.
HullGeometry TrueGeometry(const SceneFrame& s) {
  HullGeometry g;
  g.up = s.cam_from_model.linear() * Eigen::Vector3d::UnitZ();
  g.axis_point = s.cam_from_model * Eigen::Vector3d::Zero();
  g.d = -g.up.dot(g.axis_point);
  return g;
}

// Horizontal, away from the camera (as the shape prior pushes).
Eigen::Vector3d Away(const HullGeometry& g) {
  return (Eigen::Vector3d::UnitZ() - g.up * g.up.z()).normalized();
}

TEST(HullAxis, HalfTurnAboutTheTrueAxisExplainsTheView) {
  const SceneFrame& s = Bottle();
  const HullGeometry g = TrueGeometry(s);
  const HullOptions o;
  const ViewHull view(s.frame, s.mask, s.mask, g, o);
  ASSERT_GT(view.seen().size(), 1000u);
  const HalfTurnCheck at_truth = CheckHalfTurn(view, g.up, g.axis_point, o);
  const HalfTurnCheck near = CheckHalfTurn(view, g.up, g.axis_point - 0.02 * Away(g), o);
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
    const AxisPush p = PushAxisBack(view, g, away, 0.06, o);
    const double error = (p.axis_point - truth.axis_point).dot(away);
    std::cout << "[ measured ] bottle, axis " << offset * 1e3 << " mm too near: pushed "
              << p.push_m * 1e3 << " mm, left " << error * 1e3 << " mm off, in front "
              << p.start.in_front << " -> " << p.check.in_front << "\n";
    EXPECT_NEAR(error, 0.0, 0.005) << "offset " << offset;
    EXPECT_LE(p.check.in_front, o.axis_push_target);
  }
  // At the true axis nothing moves.
  EXPECT_EQ(PushAxisBack(view, truth, away, 0.06, o).push_m, 0.0);
}

TEST(HullAxis, BadPushOptionsThrow) {
  HullOptions o;
  o.axis_push_step_m = 0;
  EXPECT_THROW(o.Check(), InputError);
  o = HullOptions();
  o.axis_push_target = 1.5;
  EXPECT_THROW(o.Check(), InputError);
}

}  // namespace
}  // namespace hippo
