#include "hippo/update/fps.h"

#include <algorithm>
#include <limits>
#include <numeric>

namespace hippo {
namespace {

constexpr int kLeafSize = 32;

struct Node {
  Eigen::Vector3d lo, hi;   // bounding box
  int begin = 0, end = 0;   // range in the reordered arrays
  int left = -1, right = -1;
  double max_d = std::numeric_limits<double>::infinity();
  int arg = -1;             // reordered index of the point with max_d
};

class FpsTree {
 public:
  explicit FpsTree(const std::vector<Eigen::Vector3d>& points) : order_(points.size()) {
    std::iota(order_.begin(), order_.end(), size_t(0));
    pts_ = points;
    Build(0, int(points.size()));
    // Reorder so that each leaf is contiguous.
    std::vector<Eigen::Vector3d> reordered(points.size());
    for (size_t i = 0; i < order_.size(); ++i) reordered[i] = points[order_[i]];
    pts_ = std::move(reordered);
    dist_.assign(points.size(), std::numeric_limits<double>::infinity());
    for (auto& n : nodes_) n.arg = n.begin;
    for (int i = int(nodes_.size()) - 1; i >= 0; --i) Pull(i);
  }

  // Lowers the distances by the new sample s (a position).
  void Add(const Eigen::Vector3d& s) { Visit(0, s); }
  size_t Farthest() const { return order_[nodes_[0].arg]; }

 private:
  int Build(int begin, int end) {
    const int id = int(nodes_.size());
    nodes_.emplace_back();
    Node n;
    n.begin = begin;
    n.end = end;
    n.lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    n.hi = -n.lo;
    for (int i = begin; i < end; ++i) {
      n.lo = n.lo.cwiseMin(pts_[order_[i]]);
      n.hi = n.hi.cwiseMax(pts_[order_[i]]);
    }
    if (end - begin > kLeafSize) {
      int axis = 0;
      (n.hi - n.lo).maxCoeff(&axis);
      const int mid = (begin + end) / 2;
      std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                       [&](size_t a, size_t b) { return pts_[a][axis] < pts_[b][axis]; });
      n.left = Build(begin, mid);
      n.right = Build(mid, end);
    }
    nodes_[id] = n;
    return id;
  }

  // Is (d, index) a better "farthest" than the current (ties: lower original index)?
  bool Better(double d, int i, double best_d, int best_i) const {
    return d > best_d || (d == best_d && order_[i] < order_[best_i]);
  }

  void Pull(int id) {
    Node& n = nodes_[id];
    if (n.left < 0) {
      int arg = n.begin;
      for (int i = n.begin + 1; i < n.end; ++i)
        if (Better(dist_[i], i, dist_[arg], arg)) arg = i;
      n.arg = arg;
      n.max_d = dist_[arg];
      return;
    }
    const Node& a = nodes_[n.left];
    const Node& b = nodes_[n.right];
    const bool take_b = Better(b.max_d, b.arg, a.max_d, a.arg);
    n.arg = take_b ? b.arg : a.arg;
    n.max_d = take_b ? b.max_d : a.max_d;
  }

  void Visit(int id, const Eigen::Vector3d& s) {
    Node& n = nodes_[id];
    // Squared distance from s to the box: a lower bound for every point inside.
    const Eigen::Vector3d gap = (n.lo - s).cwiseMax(s - n.hi).cwiseMax(0.0);
    if (gap.squaredNorm() >= n.max_d) return;  // no distance in here can drop
    if (n.left < 0) {
      for (int i = n.begin; i < n.end; ++i) dist_[i] = std::min(dist_[i], (pts_[i] - s).squaredNorm());
    } else {
      Visit(n.left, s);
      Visit(n.right, s);
    }
    Pull(id);
  }

  std::vector<size_t> order_;          // reordered index -> original index
  std::vector<Eigen::Vector3d> pts_;   // reordered after Build
  std::vector<double> dist_;           // squared distance to the sample set
  std::vector<Node> nodes_;
};

}  // namespace

std::vector<size_t> FarthestPointSample(const std::vector<Eigen::Vector3d>& points, size_t k, size_t start) {
  std::vector<size_t> out;
  if (points.empty() || k == 0) return out;
  k = std::min(k, points.size());
  out.reserve(k);
  FpsTree tree(points);
  size_t next = std::min(start, points.size() - 1);
  for (size_t i = 0; i < k; ++i) {
    out.push_back(next);
    tree.Add(points[next]);
    next = tree.Farthest();
  }
  return out;
}

}  // namespace hippo
