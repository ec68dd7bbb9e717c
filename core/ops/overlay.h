// What an operation draws over the model besides its fields: a spatial structure's boxes or
// planes, segments from points to what they found. Flat float arrays, so they cross to the
// page as typed arrays (web/src/view/overlay_lines.ts draws them); a trace's steps carry one
// each too.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct Overlay {
  static constexpr size_t kBoxStride = 14;     // centre, three half axes, depth, flags
  static constexpr size_t kSegmentStride = 7;  // two points, flags
  // Flags, bits: a box or plane at a leaf of its tree; drawn in the second colour (visited
  // by a query, a rejected match).
  static constexpr uint32_t kLeaf = 1, kMarked = 2;

  /// Boxes, shallowest first: the centre, the three half axes (each a direction times the half
  /// extent), the depth in the tree and the flags.
  std::vector<float> boxes;
  std::vector<float> segments;
  /// Convex polygons (a BSP tree's planes clipped to their cells): depth, flags, the corner
  /// count n, then n corners.
  std::vector<float> planes;

  void add_box(const Vec3& centre, const std::array<Vec3, 3>& half_axes, uint32_t depth,
               uint32_t flags) {
    push(centre);
    for (const Vec3& a : half_axes) push(a);
    boxes.push_back(float(depth));
    boxes.push_back(float(flags));
  }
  void add_box(const Vec3& lo, const Vec3& hi, uint32_t depth, uint32_t flags) {
    const Vec3 half = (hi - lo) / 2;
    add_box((lo + hi) / 2, {Vec3(half.x(), 0, 0), Vec3(0, half.y(), 0), Vec3(0, 0, half.z())},
            depth, flags);
  }
  void add_segment(const Vec3& a, const Vec3& b, uint32_t flags = 0) {
    for (const Vec3& p : {a, b})
      for (int k = 0; k < 3; ++k) segments.push_back(float(p[k]));
    segments.push_back(float(flags));
  }
  void add_polygon(const std::vector<Vec3>& corners, uint32_t depth, uint32_t flags) {
    planes.push_back(float(depth));
    planes.push_back(float(flags));
    planes.push_back(float(corners.size()));
    for (const Vec3& p : corners)
      for (int k = 0; k < 3; ++k) planes.push_back(float(p[k]));
  }
  size_t box_count() const { return boxes.size() / kBoxStride; }
  size_t segment_count() const { return segments.size() / kSegmentStride; }
  bool empty() const { return boxes.empty() && segments.empty() && planes.empty(); }

 private:
  void push(const Vec3& p) {
    for (int k = 0; k < 3; ++k) boxes.push_back(float(p[k]));
  }
};

}  // namespace polylab
