#pragma once
// The visual report of a run (`report/index.html`): the paper's six panels
// per shown frame (rendered RGB, measured RGB, rendered depth, measured
// depth, RGB residual, depth residual; paper Fig. 5), the mesh after each
// update from two fixed views, and SVG plots of score, speed and, with
// ground truth, ADD / ADD-S per frame and the accuracy-threshold curve, and an
// interactive 3D view of the final mesh and the camera trajectory (view3d.h).
#include <Eigen/Geometry>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hippo/types/frame.h"
#include "hippo/types/mesh.h"

namespace hippo {

struct PanelOptions {
  int size = 192;                  // each panel is size × size [px]
  double margin = 0.25;            // crop margin around the object, fraction of its box
  double depth_residual_m = 0.02;  // colour scale of the depth residual: ± this [m]
};

// The six panels of one frame, side by side in one image (6·size × size),
// cropped around the rendered object.
ColorImage SixPanels(const RgbdFrame& frame, const Mesh& mesh, const Eigen::Isometry3d& cam_from_obj,
                     const PanelOptions& options = {});

// The mesh seen from `cam_from_obj` on a plain background (size × size),
// the object's bounding sphere filling the view.
ColorImage MeshThumbnail(const Mesh& mesh, const Eigen::Isometry3d& view_from_obj_rotation, int size = 256);

// One line series for an SVG plot.
struct Series {
  std::string name, color;  // CSS colour
  std::vector<double> x, y;
};
// A small self-contained SVG line plot.
std::string SvgPlot(const std::string& title, const std::string& x_label, const std::string& y_label,
                    const std::vector<Series>& series, double y_min = NAN, double y_max = NAN);

struct ReportFrame {
  int im_id = 0;
  std::string status;
  double score = 0, track_ms = 0, wait_ms = 0;
  bool keyframe = false;
  int mesh_version = 0;
  double add_m = NAN, adds_m = NAN;  // NAN: no ground truth
  bool has_pose = false;             // cam_from_obj holds the frame's pose (the 3D view's trajectory)
  Eigen::Isometry3d cam_from_obj = Eigen::Isometry3d::Identity();
};

struct ReportMesh {
  int version = 0;
  std::string label;                 // e.g. "prior", "keyframe 000123"
  const Mesh* mesh = nullptr;
};

struct ReportPanel {
  int im_id = 0;
  std::string caption;
  ColorImage image;                  // from SixPanels
};

struct ReportInput {
  std::string title;
  nlohmann::json summary;            // shown as a table of its top-level scalars
  std::vector<ReportFrame> frames;
  std::vector<ReportMesh> meshes;
  std::vector<ReportPanel> panels;
  Eigen::Matrix3d view_rotation = Eigen::Matrix3d::Identity();  // fixed mesh view (obj → view)
  // Per-vertex colour confidence of the final mesh (meshes.back()), 0..1, one
  // per vertex; empty: not available (the 3D view then has no toggle for it).
  std::vector<float> confidence;
};

// `text` with <, > and & as entities, for HTML element content.
std::string HtmlEscape(const std::string& text);

// Writes dir/index.html and its PNG/SVG files and the 3D view (view3d.h)
// (dir must exist).
void WriteReport(const std::filesystem::path& dir, const ReportInput& input);

}  // namespace hippo
