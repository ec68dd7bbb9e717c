// The contours of marching cubes (Lorensen and Cline 1987) in one cube, shared by marching
// cubes on a grid and dual marching cubes on an octree's dual cells. The ambiguity of every
// cube face is resolved by the asymptotic decider (Nielson and Hamann 1991), which depends on
// the face's four values only, so two cells sharing a face always agree and the surface has no
// cracks. The tables are generated, not typed in: for each sign pattern and face decision, the
// contour segments on the six faces are linked into loops around the cube.
#pragma once

#include <cstdint>
#include <vector>

#include "core/mesh/halfedge_mesh.h"
#include "core/mesh/polygon_soup.h"

namespace polylab {

/// Corner c of a cube is at (c & 1, (c >> 1) & 1, (c >> 2) & 1). Edge e joins
/// kCubeEdge[e][0] to kCubeEdge[e][1]; edges 0-3 run along x, 4-7 along y, 8-11 along z.
extern const int kCubeEdge[12][2];

/// The contour of one configuration: loops of crossed edges (at most 4 loops, 12 edges).
struct CubeContour {
  uint8_t count = 0;  // edges in all loops
  uint8_t loops = 0;
  uint8_t loop_size[4] = {};
  uint8_t edges[12] = {};
  /// Bit l: loop l crosses one cube face twice (an ambiguous face). A fan would draw a
  /// diagonal across that face, and the neighbour cube might draw the same one: such loops
  /// get a vertex at their centre instead, so every edge on a cube face is a contour segment.
  uint8_t centred = 0;
};

/// The contour of a cube with corner values v (relative to the level: inside is below 0).
/// `inside` has bit c set where v[c] < 0.
const CubeContour& cube_contour(const float v[8], int inside);

/// Appends the triangles of a contour to `soup`: each loop as a fan, or around a new vertex
/// at its centre, facing toward increasing values. `vertex[n]` is the soup vertex on the
/// contour's n-th edge. Triangles that use a vertex twice (in a collapsed dual cell, two cube
/// edges can be one edge) are left out.
void add_contour_triangles(const CubeContour& contour, const uint32_t vertex[12],
                           PolygonSoup& soup);

}  // namespace polylab
