#pragma once
// Scenes shared by the dreamer tests (header only, so the tests/**/*.cpp glob
// does not compile it on its own). Each scene is rendered at most once per
// test process, on first use, into a TempDir.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "../test_data.h"
#include "hippo/eval/mesh_metrics.h"
#include "hippo/io/scene.h"
#include "hippo/io/mesh_io.h"
#include "hippo/synth/procedural.h"
#include "hippo/synth/synth.h"
#include "hippo/types/frame.h"

namespace hippo::test {

// One frame of a rendered scene with its GT.
struct SceneFrame {
  std::filesystem::path dir;
  RgbdFrame frame;
  MaskImage mask;  // mask_visib of GT instance 0
  Eigen::Isometry3d cam_from_model = Eigen::Isometry3d::Identity();
  Mesh model;  // the GT model, metres (the mesh rendered)
};

inline SceneFrame LoadSceneFrame(const std::filesystem::path& dir, const Mesh& model,
                                 int im_id = 0) {
  SceneFrame s;
  s.dir = dir;
  const Scene scene = Scene::Open(dir);
  s.frame = scene.LoadFrame(im_id);
  s.mask = scene.LoadMask(im_id, 0, true);
  s.cam_from_model = scene.gt().at(im_id)[0].cam_from_model;
  s.model = model;
  return s;
}

// loop16 (512×512, 16 views, no noise) of `model`, rendered into the
// TempDir `name`; frame 0.
inline SceneFrame RenderLoop16(const Mesh& model, const std::string& name) {
  const auto dir = TempDir(name) / "scene";
  SynthOptions o;
  o.trajectory.kind = TrajectoryKind::kLoop16;
  SynthesizeScene(model, o, dir);
  return LoadSceneFrame(dir, model);
}

// loop16 of `model` painted by position: each vertex gets the colour
// base + gain ⊙ (|x|, y, z) (the renderer needs colours; the geometry tests
// do not use them), and normals.
inline SceneFrame RenderPaintedLoop16(Mesh model, const Eigen::Vector3d& base,
                                      const Eigen::Vector3d& gain, const std::string& name) {
  model.vertex_colors_.clear();
  for (const auto& v : model.vertices_)
    model.vertex_colors_.push_back(
        base + gain.cwiseProduct(Eigen::Vector3d(std::abs(v.x()), v.y(), v.z())));
  model.ComputeVertexNormals();
  return RenderLoop16(model, name);
}

// loop16 of the procedural demo box.
inline const SceneFrame& DemoLoop16() {
  static const SceneFrame s = RenderLoop16(MakeDemoObject(), "dreamer_demo_loop16");
  return s;
}

inline std::filesystem::path SugarBoxObj() {
  return SharedData() / "ycb_textured" / "004_sugar_box" / "004_sugar_box_textured.obj";
}

// loop16 of the YCB sugar box (needs the shared data; call after HIPPO_REQUIRE_SHARED).
inline const SceneFrame& SugarLoop16() {
  static const SceneFrame s = RenderLoop16(ReadMesh(SugarBoxObj()), "dreamer_sugar_loop16");
  return s;
}

// Chamfer ×10³ of a dreamer mesh (object frame given by pred_cam_from_obj) against the GT model.
inline double ChamferX1e3(const Mesh& mesh, const Eigen::Isometry3d& pred_cam_from_obj,
                          const SceneFrame& s) {
  return CompareMeshes(TransformedCopy(mesh, GtFromPred(s.cam_from_model, pred_cam_from_obj)),
                       s.model)
      .chamfer_x1e3;
}

}  // namespace hippo::test
