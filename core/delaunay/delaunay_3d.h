// The Delaunay tetrahedralization of points in space by randomized incremental insertion
// (Bowyer 1981, Watson 1981): points in a biased randomized order sorted along a Morton curve,
// each located by a visibility walk from the last, the tetrahedra whose circumsphere holds it
// removed and their cavity joined to it. The outside of the hull is closed by ghost tetrahedra
// on a vertex at infinity; every decision is an exact predicate (orient3d, insphere).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct Delaunay3d {
  /// Tetrahedra by point index, positively oriented: orient3d(t[0], t[1], t[2], t[3]) > 0.
  std::vector<std::array<uint32_t, 4>> tetrahedra;
  /// neighbours[t][i]: the tetrahedron across the face opposite corner i, or kHull.
  std::vector<std::array<uint32_t, 4>> neighbours;
  /// Points not used because an earlier point is at the same place.
  size_t duplicates = 0;
  static constexpr uint32_t kHull = UINT32_MAX;
};

/// The corners of the face opposite corner i of a positively oriented tetrahedron, in the
/// order that faces out of it (corner i lies below the face).
inline std::array<int, 3> face_opposite(int i) {
  static constexpr int faces[4][3] = {{1, 3, 2}, {0, 2, 3}, {0, 3, 1}, {0, 1, 2}};
  return {faces[i][0], faces[i][1], faces[i][2]};
}

/// InputError for fewer than four distinct points, or all of them in one plane.
Delaunay3d delaunay_3d(const std::vector<Vec3>& points, Progress& progress);

}  // namespace polylab
