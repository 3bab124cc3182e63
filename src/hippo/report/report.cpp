#include "hippo/report/report.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "hippo/io/image_io.h"
#include "hippo/geometry/rasterizer.h"
#include "hippo/report/view3d.h"
#include "hippo/util/error.h"
#include "hippo/util/files.h"

namespace hippo {
namespace {

using Rgb = Eigen::Vector3d;

// A perceptually ordered colour map (dark blue → green → yellow), t in [0, 1].
Rgb Ramp(double t) {
  static const Rgb stops[] = {{0.27, 0.00, 0.33}, {0.23, 0.32, 0.55}, {0.13, 0.57, 0.55},
                              {0.37, 0.79, 0.38}, {0.99, 0.91, 0.14}};
  t = std::clamp(t, 0.0, 1.0) * 4.0;
  const int i = std::min(3, int(t));
  return stops[i] + (t - i) * (stops[i + 1] - stops[i]);
}

// Diverging blue → white → red, t in [−1, 1].
Rgb Diverging(double t) {
  t = std::clamp(t, -1.0, 1.0);
  const Rgb white(1, 1, 1), blue(0.13, 0.4, 0.85), red(0.85, 0.15, 0.1);
  return t < 0 ? white + (-t) * (blue - white) : white + t * (red - white);
}

void Put(ColorImage* img, int x, int y, const Rgb& c) {
  for (int k = 0; k < 3; ++k) img->at(x, y, k) = uint8_t(std::clamp(c[k], 0.0, 1.0) * 255.0 + 0.5);
}

struct Box {
  int x0, y0, side;
};

Box CropBox(const DepthImage& rendered, double margin) {
  int x0 = rendered.width, y0 = rendered.height, x1 = -1, y1 = -1;
  for (int y = 0; y < rendered.height; ++y)
    for (int x = 0; x < rendered.width; ++x)
      if (rendered.at(x, y) > 0) x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
  if (x1 < 0) {  // nothing rendered: the image centre
    const int s = std::min(rendered.width, rendered.height) / 2;
    return {rendered.width / 2 - s / 2, rendered.height / 2 - s / 2, s};
  }
  const int side = int(std::max(x1 - x0, y1 - y0) * (1 + 2 * margin)) + 1;
  return {(x0 + x1) / 2 - side / 2, (y0 + y1) / 2 - side / 2, side};
}

}  // namespace

ColorImage SixPanels(const RgbdFrame& frame, const Mesh& mesh, const Eigen::Isometry3d& cam_from_obj,
                     const PanelOptions& o) {
  Rasterizer raster(frame.camera);
  raster.Add(mesh, cam_from_obj);
  ShadeOptions shade;
  shade.ambient = 0.7;
  shade.diffuse = 0.3;
  shade.background = Rgb(0, 0, 0);
  const RenderResult ren = raster.Resolve(shade);
  const Box box = CropBox(ren.depth, o.margin);

  // Depth colour range from the rendered object (or the measured crop).
  float zmin = 1e9f, zmax = 0;
  for (float z : ren.depth.data)
    if (z > 0) zmin = std::min(zmin, z), zmax = std::max(zmax, z);
  if (zmax <= 0) zmin = 0.2f, zmax = 2.0f;
  zmin -= 0.02f, zmax += 0.02f;

  const int s = o.size;
  ColorImage out(6 * s, s, 3, 0);
  const Rgb none(0.15, 0.15, 0.15);
  for (int py = 0; py < s; ++py)
    for (int px = 0; px < s; ++px) {
      const int x = box.x0 + int((px + 0.5) * box.side / s), y = box.y0 + int((py + 0.5) * box.side / s);
      const bool inside = x >= 0 && y >= 0 && x < frame.camera.width && y < frame.camera.height;
      Rgb p[6] = {none, none, none, none, none, none};
      if (inside) {
        const float zr = ren.depth.at(x, y), zm = frame.depth.at(x, y);
        Rgb rendered(0, 0, 0), measured;
        for (int k = 0; k < 3; ++k) rendered[k] = ren.color.at(x, y, k) / 255.0;
        for (int k = 0; k < 3; ++k) measured[k] = frame.color.at(x, y, k) / 255.0;
        p[0] = rendered;
        p[1] = measured;
        if (zr > 0) p[2] = Ramp((zr - zmin) / (zmax - zmin));
        if (zm > 0) p[3] = Ramp((zm - zmin) / (zmax - zmin));
        if (zr > 0) p[4] = Rgb::Constant(std::min(1.0, 2.0 * (rendered - measured).cwiseAbs().mean()));
        else p[4] = Rgb::Zero();
        if (zr > 0 && zm > 0) p[5] = Diverging((zm - zr) / o.depth_residual_m);
      }
      for (int k = 0; k < 6; ++k) Put(&out, k * s + px, py, p[k]);
    }
  return out;
}

ColorImage MeshThumbnail(const Mesh& mesh, const Eigen::Isometry3d& view_rotation, int size) {
  Intrinsics cam;
  cam.width = cam.height = size;
  cam.fx = cam.fy = 1.5 * size;
  cam.cx = cam.cy = 0.5 * size;
  const Eigen::Vector3d c = 0.5 * (mesh.GetMinBound() + mesh.GetMaxBound());
  double r = 1e-6;
  for (const auto& v : mesh.vertices_) r = std::max(r, (v - c).norm());
  // The bounding sphere spans 85 % of the view.
  const double d = r * cam.fx / (0.425 * size);
  Eigen::Isometry3d cam_from_obj = Eigen::Isometry3d::Identity();
  cam_from_obj.linear() = view_rotation.linear();
  cam_from_obj.translation() = Eigen::Vector3d(0, 0, d) - view_rotation.linear() * c;
  Rasterizer raster(cam);
  raster.Add(mesh, cam_from_obj);
  ShadeOptions shade;
  shade.background = Rgb(1, 1, 1);
  return raster.Resolve(shade).color;
}

std::string SvgPlot(const std::string& title, const std::string& x_label, const std::string& y_label,
                    const std::vector<Series>& series, double y_min, double y_max) {
  const double W = 560, H = 260, L = 60, R = 130, T = 28, B = 40;
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const auto& s : series)
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]), y1 = std::max(y1, s.y[i]);
    }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (std::isfinite(y_min)) y0 = y_min;
  if (std::isfinite(y_max)) y1 = y_max;
  if (x1 <= x0) x1 = x0 + 1;
  if (y1 <= y0) y1 = y0 + 1;
  auto X = [&](double x) { return L + (x - x0) / (x1 - x0) * (W - L - R); };
  auto Y = [&](double y) { return H - B - (std::clamp(y, y0, y1) - y0) / (y1 - y0) * (H - T - B); };
  std::ostringstream s;
  s << std::setprecision(4);
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
    << "' font-family='sans-serif' font-size='11'>\n<rect width='100%' height='100%' fill='white'/>\n";
  s << "<text x='" << L << "' y='16' font-size='13' font-weight='bold'>" << title << "</text>\n";
  for (int i = 0; i <= 4; ++i) {
    const double yv = y0 + (y1 - y0) * i / 4, xv = x0 + (x1 - x0) * i / 4;
    s << "<line x1='" << L << "' x2='" << W - R << "' y1='" << Y(yv) << "' y2='" << Y(yv)
      << "' stroke='#ddd'/>\n<text x='" << L - 6 << "' y='" << Y(yv) + 4 << "' text-anchor='end'>" << yv
      << "</text>\n<text x='" << X(xv) << "' y='" << H - B + 15 << "' text-anchor='middle'>" << xv << "</text>\n";
  }
  s << "<rect x='" << L << "' y='" << T << "' width='" << W - L - R << "' height='" << H - T - B
    << "' fill='none' stroke='#444'/>\n";
  s << "<text x='" << (L + W - R) / 2 << "' y='" << H - 6 << "' text-anchor='middle'>" << x_label << "</text>\n";
  s << "<text transform='translate(14," << (T + H - B) / 2 << ") rotate(-90)' text-anchor='middle'>" << y_label
    << "</text>\n";
  int row = 0;
  for (const auto& se : series) {
    s << "<polyline fill='none' stroke='" << se.color << "' stroke-width='1.5' points='";
    for (size_t i = 0; i < se.x.size(); ++i)
      if (std::isfinite(se.x[i]) && std::isfinite(se.y[i])) s << X(se.x[i]) << "," << Y(se.y[i]) << " ";
    s << "'/>\n";
    const double ly = T + 12 + 16 * row++;
    s << "<line x1='" << W - R + 10 << "' x2='" << W - R + 28 << "' y1='" << ly - 4 << "' y2='" << ly - 4
      << "' stroke='" << se.color << "' stroke-width='2'/><text x='" << W - R + 32 << "' y='" << ly << "'>"
      << se.name << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

std::string HtmlEscape(const std::string& in) {
  std::string out;
  for (char c : in) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

namespace {

// Accuracy-threshold curve: fraction of frames with error below t.
Series Curve(const std::string& name, const std::string& color, const std::vector<double>& errors_m) {
  Series s{name, color, {}, {}};
  for (int i = 0; i <= 100; ++i) {
    const double t = 0.001 * i;  // 0..10 cm
    const double n = double(std::count_if(errors_m.begin(), errors_m.end(), [&](double e) { return e < t; }));
    s.x.push_back(100 * t);
    s.y.push_back(errors_m.empty() ? 0 : 100 * n / errors_m.size());
  }
  return s;
}

}  // namespace

void WriteReport(const std::filesystem::path& dir, const ReportInput& in) {
  std::ostringstream html;
  html << "<!doctype html><html><head><meta charset='utf-8'><title>" << HtmlEscape(in.title)
       << "</title><style>body{font-family:sans-serif;margin:24px;max-width:1250px}"
          "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:3px 8px;text-align:left}"
          "img{image-rendering:pixelated;margin:2px}figure{display:inline-block;margin:4px;text-align:center}"
          ".cap{font-size:12px;color:#444}</style></head><body>\n<h1>"
       << HtmlEscape(in.title) << "</h1>\n<h2>Summary</h2><table>\n";
  for (auto it = in.summary.begin(); it != in.summary.end(); ++it)
    if (!it.value().is_structured()) {
      std::string v = it.value().is_string() ? it.value().get<std::string>() : it.value().dump();
      if (it.value().is_number_float()) {
        char b[32];
        std::snprintf(b, sizeof b, "%.4g", it.value().get<double>());
        v = b;
      }
      html << "<tr><th>" << HtmlEscape(it.key()) << "</th><td>" << HtmlEscape(v) << "</td></tr>\n";
    }
  html << "</table>\n";
  html << WriteView3d(dir, in);

  // Plots.
  Series score{"score", "#1f77b4", {}, {}}, ms{"track ms", "#2ca02c", {}, {}}, wait{"wait ms", "#d62728", {}, {}};
  Series add{"ADD", "#1f77b4", {}, {}}, adds{"ADD-S", "#ff7f0e", {}, {}}, kf{"keyframe", "#9467bd", {}, {}};
  std::vector<double> add_e, adds_e;
  bool has_gt = false;
  for (const auto& f : in.frames) {
    score.x.push_back(f.im_id), score.y.push_back(f.score);
    ms.x.push_back(f.im_id), ms.y.push_back(f.track_ms);
    wait.x.push_back(f.im_id), wait.y.push_back(f.wait_ms);
    if (f.keyframe) kf.x.push_back(f.im_id), kf.y.push_back(1.0);
    if (!std::isnan(f.add_m)) {
      has_gt = true;
      add.x.push_back(f.im_id), add.y.push_back(1000 * f.add_m), add_e.push_back(f.add_m);
      adds.x.push_back(f.im_id), adds.y.push_back(1000 * f.adds_m), adds_e.push_back(f.adds_m);
    }
  }
  auto write = [&](const std::string& name, const std::string& text) {
    WriteFileAtomic(dir / name, text);
    html << "<img src='" << name << "'>\n";
  };
  html << "<h2>Per frame</h2>\n";
  write("score.svg", SvgPlot("Fit score per frame", "image id", "score", {score}, 0, 1));
  write("speed.svg", SvgPlot("Time per frame", "image id", "ms", {ms, wait}, 0));
  if (has_gt) {
    write("add.svg", SvgPlot("Pose error per frame", "image id", "mm", {add, adds}, 0));
    write("accuracy.svg", SvgPlot("Accuracy-threshold curve", "threshold [cm]", "% frames",
                                  {Curve("ADD", "#1f77b4", add_e), Curve("ADD-S", "#ff7f0e", adds_e)}, 0, 100));
  }

  html << "<h2>Mesh after each update</h2><p class='cap'>Two fixed views: the first frame's and the opposite side.</p>\n";
  Eigen::Isometry3d front = Eigen::Isometry3d::Identity(), back = Eigen::Isometry3d::Identity();
  front.linear() = in.view_rotation;
  back.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix() * in.view_rotation;
  for (const auto& m : in.meshes) {
    if (!m.mesh || m.mesh->triangles_.empty()) continue;
    const std::string a = "mesh_" + std::to_string(m.version) + "_front.png";
    const std::string b = "mesh_" + std::to_string(m.version) + "_back.png";
    WriteAtomicWith(dir / a, [&](const std::filesystem::path& p) { WritePng(p, MeshThumbnail(*m.mesh, front, 200)); });
    WriteAtomicWith(dir / b, [&](const std::filesystem::path& p) { WritePng(p, MeshThumbnail(*m.mesh, back, 200)); });
    html << "<figure><img src='" << a << "'><img src='" << b << "'><div class='cap'>v" << m.version << ": "
         << HtmlEscape(m.label) << ", " << m.mesh->vertices_.size() << " vertices</div></figure>\n";
  }

  html << "<h2>Frames</h2><p class='cap'>Panels: rendered RGB, measured RGB, rendered depth, measured depth, "
          "RGB residual (brighter = larger), depth residual (blue: measured nearer, red: farther; ±2 cm).</p>\n";
  for (const auto& p : in.panels) {
    const std::string name = "frame_" + std::to_string(p.im_id) + ".png";
    WriteAtomicWith(dir / name, [&](const std::filesystem::path& path) { WritePng(path, p.image); });
    html << "<figure><img src='" << name << "'><div class='cap'>" << HtmlEscape(p.caption) << "</div></figure><br>\n";
  }
  html << "</body></html>\n";
  WriteFileAtomic(dir / "index.html", html.str());
}

}  // namespace hippo
