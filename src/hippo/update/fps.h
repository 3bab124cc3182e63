#pragma once
// Exact farthest point sampling (paper §III-C downsamples the measured cloud
// to ≤ 30,000 points with FPS), made fast by pruning with a k-d tree.
//
// Plain FPS updates every point's distance to the sample set for each new
// sample: O(N·k), ≈ 3.8 s for 120k → 30k in Open3D 0.16 here. Each tree node
// here keeps its bounding box and the largest distance-to-sample-set of its
// points; a new sample can only lower the distances of points nearer to it
// than those distances, so a node whose box is farther than its largest
// distance is skipped whole. The node maxima give the next farthest point.
// The result is the same as the plain algorithm's (same start, ties to the
// lower index), which a differential test against Open3D checks.
#include <Eigen/Core>
#include <vector>

namespace hippo {

// Indices of min(k, n) points chosen by FPS starting from index `start`
// (Open3D starts from 0), in the order chosen.
std::vector<size_t> FarthestPointSample(const std::vector<Eigen::Vector3d>& points, size_t k,
                                        size_t start = 0);

}  // namespace hippo
