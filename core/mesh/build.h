// Construction of a halfedge mesh from indexed polygons, and the way back.
#pragma once

#include <string>
#include <vector>

#include "core/mesh/halfedge_mesh.h"
#include "core/mesh/polygon_soup.h"

namespace polylab {

enum class NonManifoldPolicy {
  /// Throw InputError naming the first offending edge, vertex or face.
  Reject,
  /// Repair: cut non-manifold and inconsistently oriented edges into boundary, give every fan
  /// of faces around a non-manifold vertex its own copy of the vertex, and drop faces that use
  /// a vertex twice.
  Split,
};

struct BuildParams {
  NonManifoldPolicy policy = NonManifoldPolicy::Split;
};

/// What the builder found and repaired. A mesh that needed no repair is manifold as given.
struct BuildReport {
  size_t non_manifold_edges = 0;        // edges used by three or more faces
  size_t inconsistent_edges = 0;        // edges used twice in the same direction
  size_t non_manifold_vertices = 0;     // vertices whose faces form more than one fan
  size_t added_vertices = 0;            // copies made to split non-manifold vertices
  size_t degenerate_faces = 0;          // faces dropped because they use a vertex twice
  std::vector<uint32_t> dropped_faces;  // their indices in the input
  std::vector<std::string> warnings;    // the reader's (PolygonSoup::warnings)
  bool manifold() const {
    return non_manifold_edges == 0 && inconsistent_edges == 0 && non_manifold_vertices == 0;
  }
};

struct BuildResult {
  HalfedgeMesh mesh;
  BuildReport report;
  /// For every vertex of the mesh, the input vertex it came from (copies share an origin).
  std::vector<uint32_t> vertex_origin;
  /// For every face of the mesh, the input face it came from.
  std::vector<uint32_t> face_origin;
};

/// Builds a halfedge mesh. Vertex and face order is kept (split copies are appended); soup
/// attributes become the properties v:normal, v:color, v:texcoord, h:texcoord (the corner at the
/// halfedge's to-vertex), and v:<name> / f:<name> for scalar fields.
/// Throws InputError for an out-of-range index, a face with fewer than 3 vertices, attribute
/// arrays of the wrong length, and (with Reject) for any non-manifold or degenerate element.
/// Cost: O(corners) time and memory.
BuildResult build_mesh(const PolygonSoup& soup, const BuildParams& params = {});

/// The mesh as indexed polygons, live elements only, in their current order, with the
/// attributes named above.
PolygonSoup to_soup(const HalfedgeMesh& mesh);

/// Adds the mesh's attributes that PolygonSoup carries (above) to a soup whose vertices and
/// faces came from these of the mesh, in this order (per-corner UVs excepted).
void add_soup_attributes(const HalfedgeMesh& mesh, const std::vector<VertexId>& vertices,
                         const std::vector<FaceId>& faces, PolygonSoup& soup);

/// The mesh made of the faces where keep[f] is set (indexed by FaceId), with the vertices they
/// use and the attributes PolygonSoup carries. Removing faces can leave two fans touching at a
/// vertex; such vertices are split (the report counts them). O(corners).
BuildResult keep_faces(const HalfedgeMesh& mesh, const std::vector<char>& keep);

/// Convenience for tests and generators: builds, rejecting anything non-manifold.
HalfedgeMesh mesh_from_polygons(const std::vector<Vec3>& positions,
                                const std::vector<std::vector<uint32_t>>& faces);

}  // namespace polylab
