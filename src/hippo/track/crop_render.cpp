#include "hippo/track/crop_render.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "hippo/io/mesh_io.h"
#include "hippo/util/error.h"
#include "hippo/util/parallel.h"

namespace hippo {

namespace {

// +1 / -1 when every edge is shared by exactly two faces that traverse it in
// opposite directions (closed and consistently wound) and the signed volume
// says the winding faces out / in; 0 otherwise. Vertices at the same position
// (to 1 µm) count as one: textured meshes split them at UV seams and sharp
// edges.
int WindingSign(const Mesh& m) {
  std::unordered_map<uint64_t, int> weld;
  std::vector<int> id(m.vertices_.size());
  for (size_t i = 0; i < id.size(); ++i) {
    const Eigen::Vector3d& p = m.vertices_[i];
    uint64_t h = 1469598103934665603ull;
    for (int k = 0; k < 3; ++k) h = (h ^ uint64_t(std::llround(p[k] * 1e6))) * 1099511628211ull;
    id[i] = weld.emplace(h, int(i)).first->second;
  }
  std::unordered_map<uint64_t, int> directed;
  directed.reserve(3 * m.triangles_.size());
  auto key = [](int a, int b) { return (uint64_t(uint32_t(a)) << 32) | uint32_t(b); };
  for (const auto& t : m.triangles_) {
    const int a = id[t[0]], b = id[t[1]], c = id[t[2]];
    if (a == b || b == c || a == c) continue;  // degenerate: renders nothing
    for (const auto& [p, q] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}})
      if (++directed[key(p, q)] > 1) return 0;
  }
  for (const auto& [k, n] : directed)
    if (!directed.count(key(int(k & 0xffffffffu), int(k >> 32)))) return 0;
  double volume = 0;
  for (const auto& t : m.triangles_)
    volume += m.vertices_[t[0]].dot(m.vertices_[t[1]].cross(m.vertices_[t[2]]));
  return volume > 0 ? 1 : volume < 0 ? -1 : 0;
}

float Intensity(double r, double g, double b) { return float(0.299 * r + 0.587 * g + 0.114 * b); }

// Per-thread scratch of the rasteriser: reused so that a render allocates
// nothing once warm (fresh pages cost more than the rendering here).
struct ZBuffer {
  std::vector<float> depth;
  std::vector<int32_t> tri;
  std::vector<float> l1, l2;  // screen-space weights of vertices 1 and 2
};
struct Scratch {
  std::vector<Eigen::Vector3f> cam;
  std::vector<float> sx, sy, iz;
  ZBuffer part[2];  // the two halves of the triangle list, one per thread
};

}  // namespace

CropRenderer::CropRenderer(const Mesh& mesh, int texture_max_px, std::vector<float> vertex_weight) {
  Require(!mesh.vertices_.empty() && !mesh.triangles_.empty(), "renderer",
          "the mesh has no vertices or no faces");
  Require(vertex_weight.empty() || vertex_weight.size() == mesh.vertices_.size(), "renderer",
          "one weight per vertex needed");
  vertex_weight_ = std::move(vertex_weight);
  Mesh m = mesh;
  if (!m.HasVertexNormals()) m.ComputeVertexNormals();
  for (size_t i = 0; i < m.vertices_.size(); ++i) {
    v_.push_back(m.vertices_[i].cast<float>());
    n_.push_back(m.vertex_normals_[i].cast<float>());
  }
  tri_ = m.triangles_;
  for (const auto& t : tri_)
    for (int k = 0; k < 3; ++k)
      Require(t[k] >= 0 && t[k] < int(v_.size()), "renderer", "face index out of range");
  if (HasTexture(m)) {
    const auto tex = ShrinkTexture(m.textures_[0], texture_max_px);
    tex_w_ = tex.width_, tex_h_ = tex.height_;
    const int ch = tex.num_of_channels_, bpc = tex.bytes_per_channel_;
    Require(bpc == 1 && ch >= 1, "renderer", "the texture must be 8-bit");
    tex_.resize(size_t(tex_w_) * tex_h_);
    for (size_t i = 0; i < tex_.size(); ++i) {
      const uint8_t* p = &tex.data_[i * ch];
      tex_[i] = ch >= 3 ? uint8_t(std::lround(Intensity(p[0], p[1], p[2]))) : p[0];
    }
    for (const auto& uv : m.triangle_uvs_) {
      // The texture lookup wraps without a modulo, which needs finite UVs.
      Require(uv.allFinite(), "renderer", "a texture coordinate is not finite");
      uv_.push_back(uv.cast<float>());
    }
  } else {
    for (size_t i = 0; i < v_.size(); ++i) {
      const Eigen::Vector3d c =
          m.HasVertexColors() ? m.vertex_colors_[i] : Eigen::Vector3d::Constant(0.7);
      vertex_gray_.push_back(Intensity(c[0], c[1], c[2]));
    }
  }
  cull_sign_ = WindingSign(m);
}

CropRenderer CropRenderer::WithVertexColors(const std::vector<Eigen::Vector3d>& colors,
                                            std::vector<float> vertex_weight) const {
  Require(tex_.empty(), "renderer", "the mesh is textured: its colours are not per vertex");
  Require(colors.size() == v_.size(), "renderer", "one colour per vertex needed");
  Require(vertex_weight.empty() || vertex_weight.size() == v_.size(), "renderer",
          "one weight per vertex needed");
  CropRenderer r = *this;
  for (size_t i = 0; i < colors.size(); ++i) r.vertex_gray_[i] = Intensity(colors[i][0], colors[i][1], colors[i][2]);
  r.vertex_weight_ = std::move(vertex_weight);
  return r;
}

void CropRenderer::Render(const Intrinsics& K, const Eigen::Isometry3d& cam_from_obj,
                          CropRender* out, double near_m) const {
  // The calling thread's scratch, shared with the loops' threads by
  // reference (a thread_local named inside a lambda is the running thread's).
  thread_local Scratch scratch;
  Scratch& s = scratch;
  const int S = K.width;
  const size_t npx = size_t(S) * K.height;
  out->size = S;
  out->depth.resize(npx);
  out->normal.resize(npx);
  out->gray.resize(npx);
  const bool weighted = !vertex_weight_.empty();
  out->weight.resize(weighted ? npx : 0);
  for (ZBuffer& z : s.part) {
    z.depth.assign(npx, 0.f);
    z.tri.assign(npx, -1);
    z.l1.resize(npx);
    z.l2.resize(npx);
  }
  const Eigen::Matrix3f R = cam_from_obj.linear().cast<float>();
  const Eigen::Vector3f t = cam_from_obj.translation().cast<float>();
  const float fx = float(K.fx), fy = float(K.fy), cx = float(K.cx), cy = float(K.cy),
              near = float(near_m);
  const int nv = int(v_.size());
  s.cam.resize(nv), s.sx.resize(nv), s.sy.resize(nv), s.iz.resize(nv);
  ParallelBlocks(nv, kCropBlocks, [&](int, int i0, int i1) {
    for (int i = i0; i < i1; ++i) {
      const Eigen::Vector3f p = R * v_[i] + t;
      s.cam[i] = p;
      s.iz[i] = p.z() > near ? 1.f / p.z() : 0.f;
      s.sx[i] = fx * p.x() * s.iz[i] + cx;
      s.sy[i] = fy * p.y() * s.iz[i] + cy;
    }
  });
  // Two z-buffers, each for alternate runs of triangles rather than halves:
  // a scan's triangle order is spatial, and alternate runs give each thread
  // a share of every part of the object. The merge keeps the nearer sample
  // and, at equal depth, the lower triangle index: the same pixels as one
  // pass over all triangles in order, on any number of threads.
  const int nf = int(tri_.size());
  constexpr int kRun = 256;
  ParallelFor(2, [&](int part) {
    ZBuffer& zb = s.part[part];
    float* depth = zb.depth.data();
    for (int run = part * kRun; run < nf; run += 2 * kRun)
      for (int f = run; f < std::min(nf, run + kRun); ++f) {
        const int a = tri_[f][0], b = tri_[f][1], c = tri_[f][2];
        if (s.iz[a] == 0.f || s.iz[b] == 0.f || s.iz[c] == 0.f) continue;
        if (cull_sign_ != 0) {
          // Back-facing: the outward normal points away from the camera.
          const Eigen::Vector3f n = (s.cam[b] - s.cam[a]).cross(s.cam[c] - s.cam[a]);
          if (cull_sign_ * n.dot(s.cam[a]) >= 0) continue;
        }
        const float x0f = s.sx[a], x1f = s.sx[b], x2f = s.sx[c];
        const float y0f = s.sy[a], y1f = s.sy[b], y2f = s.sy[c];
        const float area = (x1f - x0f) * (y2f - y0f) - (x2f - x0f) * (y1f - y0f);
        if (std::abs(area) < 1e-12f) continue;
        const int xa = std::max(0, int(std::ceil(std::min({x0f, x1f, x2f}))));
        const int xb = std::min(S - 1, int(std::floor(std::max({x0f, x1f, x2f}))));
        const int ya = std::max(0, int(std::ceil(std::min({y0f, y1f, y2f}))));
        const int yb = std::min(K.height - 1, int(std::floor(std::max({y0f, y1f, y2f}))));
        if (xa > xb || ya > yb) continue;
        const float inv = 1.f / area;
        // Edge functions (weights of vertices 1 and 2), affine in x and y.
        const float e1x = -(y0f - y2f) * inv, e1y = (x0f - x2f) * inv;  // weight of b
        const float e2x = -(y1f - y0f) * inv, e2y = (x1f - x0f) * inv;  // weight of c
        const float e1c = ((x0f - x2f) * (ya - y2f) - (y0f - y2f) * (xa - x2f)) * inv;
        const float e2c = ((x1f - x0f) * (ya - y0f) - (y1f - y0f) * (xa - x0f)) * inv;
        const float iza = s.iz[a], izb = s.iz[b], izc = s.iz[c];
        for (int y = ya; y <= yb; ++y) {
          float w1 = e1c + e1y * (y - ya), w2 = e2c + e2y * (y - ya);
          for (int x = xa; x <= xb; ++x, w1 += e1x, w2 += e2x) {
            const float w0 = 1.f - w1 - w2;
            if (w0 < 0 || w1 < 0 || w2 < 0) continue;
            // 1/z is affine in screen space: perspective-correct depth.
            const float z = 1.f / (w0 * iza + w1 * izb + w2 * izc);
            const size_t i = size_t(y) * S + x;
            if (depth[i] != 0.f && z >= depth[i]) continue;
            depth[i] = z;
            zb.tri[i] = f;
            zb.l1[i] = w1, zb.l2[i] = w2;
          }
        }
      }
  });
  // Resolve each visible pixel once: perspective-correct barycentrics, then
  // normal and intensity.
  const bool textured = !tex_.empty();
  int covered[kCropBlocks] = {};
  ParallelBlocks(int(npx), kCropBlocks, [&](int block, int i0, int i1) {
    int n_covered = 0;  // a local count: a shared array would bounce its cache line
    for (int i = i0; i < i1; ++i) {
      const ZBuffer& z0 = s.part[0];
      const ZBuffer& z1 = s.part[1];
      const bool second = z1.tri[i] >= 0 && (z0.tri[i] < 0 || z1.depth[i] < z0.depth[i] ||
                                             (z1.depth[i] == z0.depth[i] && z1.tri[i] < z0.tri[i]));
      const ZBuffer& zb = second ? z1 : z0;
      const int f = zb.tri[i];
      out->depth[i] = 0.f, out->normal[i].setZero(), out->gray[i] = 0.f;
      if (weighted) out->weight[i] = 0.f;
      if (f < 0) continue;
      ++n_covered;
      const int a = tri_[f][0], b = tri_[f][1], c = tri_[f][2];
      const float z = zb.depth[i];
      out->depth[i] = z;
      const float b1 = zb.l1[i] * s.iz[b] * z, b2 = zb.l2[i] * s.iz[c] * z, b0 = 1.f - b1 - b2;
      Eigen::Vector3f n = R * (b0 * n_[a] + b1 * n_[b] + b2 * n_[c]);
      const int x = int(i % S), y = int(i / S);
      const Eigen::Vector3f ray((x - cx) / fx, (y - cy) / fy, 1.f);
      if (n.dot(ray) > 0) n = -n;  // two-sided: face the camera
      const float len = n.norm();
      out->normal[i] = len > 0 ? Eigen::Vector3f(n / len) : Eigen::Vector3f::Zero();
      if (weighted) out->weight[i] = b0 * vertex_weight_[a] + b1 * vertex_weight_[b] + b2 * vertex_weight_[c];
      if (!textured) {
        out->gray[i] = b0 * vertex_gray_[a] + b1 * vertex_gray_[b] + b2 * vertex_gray_[c];
        continue;
      }
      // Bilinear intensity, SampleTexture's convention (v = 0 at the bottom
      // row, u wraps, v clamps).
      const Eigen::Vector2f uv = b0 * uv_[3 * f] + b1 * uv_[3 * f + 1] + b2 * uv_[3 * f + 2];
      const float u = (uv.x() >= 0 && uv.x() <= 1) ? uv.x() : uv.x() - std::floor(uv.x());
      const float v = (uv.y() >= 0 && uv.y() <= 1) ? uv.y() : uv.y() - std::floor(uv.y());
      const float tx = u * tex_w_ - 0.5f, ty = (1.f - v) * tex_h_ - 0.5f;
      const int x0 = int(std::floor(tx)), y0 = int(std::floor(ty));
      const float ax = tx - x0, ay = ty - y0;
      // u is in [0, 1], so x0 is in [-1, tex_w_ - 1]: the wrap needs no modulo.
      const int xa = x0 < 0 ? x0 + tex_w_ : x0 >= tex_w_ ? x0 - tex_w_ : x0;
      const int xb = xa + 1 == tex_w_ ? 0 : xa + 1;
      const int ya = std::clamp(y0, 0, tex_h_ - 1), yb = std::clamp(y0 + 1, 0, tex_h_ - 1);
      const uint8_t* T = tex_.data();
      const float g = (1 - ax) * (1 - ay) * T[size_t(ya) * tex_w_ + xa] +
                      ax * (1 - ay) * T[size_t(ya) * tex_w_ + xb] +
                      (1 - ax) * ay * T[size_t(yb) * tex_w_ + xa] +
                      ax * ay * T[size_t(yb) * tex_w_ + xb];
      out->gray[i] = g / 255.f;
    }
    covered[block] = n_covered;
  });
  out->covered = 0;
  for (int c : covered) out->covered += c;
}

}  // namespace hippo
