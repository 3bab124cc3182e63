#include "hippo/geometry/rasterizer.h"

#include <algorithm>
#include <cmath>

#include "hippo/io/mesh_io.h"
#include "hippo/util/error.h"

namespace hippo {

void ShadeOptions::Check() const {
  Require(ambient >= 0 && diffuse >= 0 && ambient + diffuse <= 2, "ShadeOptions",
          "ambient and diffuse must be >= 0");
  Require(light_dir_cam.allFinite() && light_dir_cam.norm() > 0, "ShadeOptions",
          "light direction must be a finite non-zero vector");
}

Rasterizer::Rasterizer(const Intrinsics& camera, double near_m) : camera_(camera), near_(near_m) {
  camera_.Check();
  Require(near_m > 0, "Rasterizer", "near plane must be > 0");
  Clear();
}

void Rasterizer::Clear() {
  const int w = camera_.width, h = camera_.height;
  drawn_.clear();
  depth_ = DepthImage(w, h, 1, 0.f);
  object_ = Image<int32_t>(w, h, 1, -1);
  triangle_ = Image<int32_t>(w, h, 1, -1);
  bary_ = Image<float>(w, h, 2, 0.f);
}

int Rasterizer::Add(const Mesh& mesh, const Eigen::Isometry3d& cam_from_obj) {
  const int index = int(drawn_.size());
  drawn_.push_back({&mesh, cam_from_obj});
  const Eigen::Matrix3d R = cam_from_obj.linear();
  const Eigen::Vector3d t = cam_from_obj.translation();
  std::vector<Eigen::Vector3d> cam(mesh.vertices_.size());
  for (size_t i = 0; i < cam.size(); ++i) cam[i] = R * mesh.vertices_[i] + t;
  for (size_t f = 0; f < mesh.triangles_.size(); ++f) {
    const Eigen::Vector3i& tri = mesh.triangles_[f];
    const Eigen::Vector3d p[3] = {cam[tri[0]], cam[tri[1]], cam[tri[2]]};
    DrawTriangle(p, index, int(f));
  }
  return index;
}

// Clips the triangle against the near plane (Sutherland–Hodgman, one plane),
// keeping each clipped vertex's barycentric weights in the original triangle,
// then scan-converts the resulting fan with pixel centres at integer coords.
void Rasterizer::DrawTriangle(const Eigen::Vector3d* p, int object, int tri) {
  struct V {
    Eigen::Vector3d pos;
    Eigen::Vector3d bary;
  };
  V in[3] = {{p[0], {1, 0, 0}}, {p[1], {0, 1, 0}}, {p[2], {0, 0, 1}}};
  if (in[0].pos.z() < near_ && in[1].pos.z() < near_ && in[2].pos.z() < near_) return;
  V poly[4];
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const V& a = in[i];
    const V& b = in[(i + 1) % 3];
    const bool a_in = a.pos.z() >= near_, b_in = b.pos.z() >= near_;
    if (a_in) poly[n++] = a;
    if (a_in != b_in) {
      const double s = (near_ - a.pos.z()) / (b.pos.z() - a.pos.z());
      poly[n++] = {a.pos + s * (b.pos - a.pos), a.bary + s * (b.bary - a.bary)};
    }
  }
  const int w = camera_.width, h = camera_.height;
  for (int k = 1; k + 1 < n; ++k) {
    const V* v[3] = {&poly[0], &poly[k], &poly[k + 1]};
    double sx[3], sy[3], iz[3];
    for (int i = 0; i < 3; ++i) {
      iz[i] = 1.0 / v[i]->pos.z();
      sx[i] = camera_.fx * v[i]->pos.x() * iz[i] + camera_.cx;
      sy[i] = camera_.fy * v[i]->pos.y() * iz[i] + camera_.cy;
    }
    const double area = (sx[1] - sx[0]) * (sy[2] - sy[0]) - (sx[2] - sx[0]) * (sy[1] - sy[0]);
    if (std::abs(area) < 1e-12) continue;
    const int x0 = std::max(0, int(std::ceil(std::min({sx[0], sx[1], sx[2]}))));
    const int x1 = std::min(w - 1, int(std::floor(std::max({sx[0], sx[1], sx[2]}))));
    const int y0 = std::max(0, int(std::ceil(std::min({sy[0], sy[1], sy[2]}))));
    const int y1 = std::min(h - 1, int(std::floor(std::max({sy[0], sy[1], sy[2]}))));
    if (x0 > x1 || y0 > y1) continue;
    const double inv_area = 1.0 / area;
    // Edge function e_i(x, y) is the weight of vertex i; affine in x and y.
    auto edge = [&](int i, double x, double y) {
      const int a = (i + 1) % 3, b = (i + 2) % 3;
      return ((sx[b] - sx[a]) * (y - sy[a]) - (sy[b] - sy[a]) * (x - sx[a])) * inv_area;
    };
    // Step of each edge function per pixel along x (rows restart from edge()).
    double dx[3];
    for (int i = 0; i < 3; ++i) dx[i] = -(sy[(i + 2) % 3] - sy[(i + 1) % 3]) * inv_area;
    for (int y = y0; y <= y1; ++y) {
      double l[3];
      for (int i = 0; i < 3; ++i) l[i] = edge(i, x0, y);
      for (int x = x0; x <= x1; ++x, l[0] += dx[0], l[1] += dx[1], l[2] += dx[2]) {
        if (l[0] < 0 || l[1] < 0 || l[2] < 0) continue;
        // 1/z is affine in screen space: perspective-correct interpolation.
        const double w0 = l[0] * iz[0], w1 = l[1] * iz[1], w2 = l[2] * iz[2];
        const double sum = w0 + w1 + w2;
        const float z = float(1.0 / sum);
        float& zb = depth_.at(x, y);
        if (zb != 0.f && z >= zb) continue;
        zb = z;
        object_.at(x, y) = object;
        triangle_.at(x, y) = tri;
        const Eigen::Vector3d b = (w0 * v[0]->bary + w1 * v[1]->bary + w2 * v[2]->bary) / sum;
        bary_.at(x, y, 0) = float(b[1]);
        bary_.at(x, y, 1) = float(b[2]);
      }
    }
  }
}

MaskImage Rasterizer::Coverage(int index) const {
  MaskImage m(camera_.width, camera_.height, 1, 0);
  for (size_t i = 0; i < m.data.size(); ++i) m.data[i] = object_.data[i] == index ? 255 : 0;
  return m;
}

RenderResult Rasterizer::Resolve(const ShadeOptions& o) const {
  o.Check();
  const int w = camera_.width, h = camera_.height;
  RenderResult r;
  r.depth = depth_;
  r.object_index = object_;
  r.color = ColorImage(w, h, 3);
  if (o.normals) r.normal = Image<float>(w, h, 3, 0.f);
  const Eigen::Vector3d light = o.light_dir_cam.normalized();
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int obj = object_.at(x, y);
      Eigen::Vector3d rgb = o.background;
      if (obj >= 0) {
        const Drawn& d = drawn_[obj];
        const Mesh& m = *d.mesh;
        const int f = triangle_.at(x, y);
        const Eigen::Vector3i& tri = m.triangles_[f];
        const double b1 = bary_.at(x, y, 0), b2 = bary_.at(x, y, 1), b0 = 1.0 - b1 - b2;
        if (HasTexture(m)) {
          const int mat = m.triangle_material_ids_.empty() ? 0 : m.triangle_material_ids_[f];
          const Eigen::Vector2d uv = b0 * m.triangle_uvs_[3 * f] + b1 * m.triangle_uvs_[3 * f + 1] +
                                     b2 * m.triangle_uvs_[3 * f + 2];
          rgb = SampleTexture(m.textures_[std::clamp(mat, 0, int(m.textures_.size()) - 1)], uv.x(),
                              uv.y());
        } else if (m.HasVertexColors()) {
          rgb = b0 * m.vertex_colors_[tri[0]] + b1 * m.vertex_colors_[tri[1]] +
                b2 * m.vertex_colors_[tri[2]];
        } else {
          rgb = Eigen::Vector3d::Constant(0.7);
        }
        if (o.shading || o.normals) {
          Eigen::Vector3d n;
          if (m.HasVertexNormals()) {
            n = b0 * m.vertex_normals_[tri[0]] + b1 * m.vertex_normals_[tri[1]] +
                b2 * m.vertex_normals_[tri[2]];
          } else {
            n = (m.vertices_[tri[1]] - m.vertices_[tri[0]])
                    .cross(m.vertices_[tri[2]] - m.vertices_[tri[0]]);
          }
          n = d.cam_from_obj.linear() * n;
          const Eigen::Vector3d ray = camera_.Backproject(x, y, 1.0);
          if (n.dot(ray) > 0) n = -n;  // two-sided: face the camera
          const double len = n.norm();
          if (o.normals && len > 0)
            for (int c = 0; c < 3; ++c) r.normal.at(x, y, c) = float(n[c] / len);
          if (o.shading) {
            const double lambert = len > 0 ? std::max(0.0, n.dot(light) / len) : 1.0;
            rgb *= o.ambient + o.diffuse * lambert;
          }
        }
      }
      for (int c = 0; c < 3; ++c)
        r.color.at(x, y, c) = uint8_t(std::clamp(rgb[c], 0.0, 1.0) * 255.0 + 0.5);  // round, non-negative
    }
  }
  return r;
}

}  // namespace hippo
