// A bounding-volume hierarchy over triangles for closest-point queries and ray casts: the
// surface a remesher projects onto, the reference a distance measure samples against, and the
// object a simulated range scanner sees.
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <vector>

#include "core/geometry/closest_point.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

class TriangleBvh {
 public:
  /// Indexes the triangles of a mesh (polygons are fan-triangulated). The BVH keeps its own
  /// copy of the geometry, so the mesh may change afterwards. O(n log n) to build.
  explicit TriangleBvh(const HalfedgeMesh& mesh);
  /// Indexes free triangles (a, b, c); face(i) is then i. Degenerate ones are allowed: a
  /// segment (a, b, b) makes a BVH of polylines (the feature lines a remesher keeps).
  explicit TriangleBvh(const std::vector<std::array<Vec3, 3>>& triangles);

  struct Hit {
    Vec3 point = Vec3::Zero();
    double distance = 0;
    uint32_t triangle = UINT32_MAX;  // index into triangles(); face() gives the mesh face
    TriangleFeature feature = TriangleFeature::Face;  // where on it (closest-point queries)
  };

  /// The closest point of the surface to p. O(log n) expected. Throws on an empty BVH.
  /// `visited` (if given) receives the nodes the search opened, as node_boxes() numbers them.
  Hit closest(const Vec3& p, std::vector<uint32_t>* visited = nullptr) const;

  /// The closest point, searching only within `max_distance` (faster when the answer is near);
  /// distance = infinity when nothing is that close.
  Hit closest_within(const Vec3& p, double max_distance,
                     std::vector<uint32_t>* visited = nullptr) const;
  /// Whether any triangle is within `distance` of p (strictly): stops at the first one.
  /// `hint` is a triangle tried first, and becomes the one found (nearby queries in a row
  /// then often settle with one test).
  bool any_within(const Vec3& p, double distance, uint32_t& hint) const;

  /// The first triangle the ray origin + t * direction (t in (0, max_t)) meets, by
  /// Moller-Trumbore; distance = t (the ray's length when direction is a unit vector), or
  /// infinity for no hit. Nearer boxes first, so the search stops early. O(log n) expected.
  Hit raycast(const Vec3& origin, const Vec3& direction,
              double max_t = std::numeric_limits<double>::infinity()) const;
  /// The unit normal of a triangle (a, b, c order: counter-clockwise faces it).
  Vec3 triangle_normal(uint32_t triangle) const;

  size_t size() const { return triangles_.size(); }
  /// The nodes' boxes, shallowest first.
  struct NodeBox {
    Vec3 min, max;
    uint32_t node;  // the number closest() reports it by
    uint32_t depth;
    bool leaf;
  };
  std::vector<NodeBox> node_boxes() const;
  FaceId face(uint32_t triangle) const { return FaceId(face_of_[triangle]); }
  /// Barycentric coordinates of a point on triangle t (for interpolating attributes).
  Vec3 barycentric(uint32_t triangle, const Vec3& p) const;

 private:
  struct Triangle {
    Vec3 a, b, c;
  };
  struct Node {
    Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Zero();
    uint32_t left_or_first = 0;  // child index (internal) or first triangle (leaf)
    uint32_t count = 0;          // 0 for internal nodes
  };
  struct BuildItem;
  void build_nodes();
  void build(std::vector<BuildItem>& items, uint32_t node, uint32_t first, uint32_t count,
             int depth);
  template <class Visit>
  void visit_near(const Vec3& p, const double& bound2, Visit&& visit,
                  std::vector<uint32_t>* visited = nullptr) const;
  // Squared distance from p to a triangle, and optionally the closest point on it.
  double distance2(uint32_t triangle, const Vec3& p, Vec3* closest = nullptr,
                   TriangleFeature* feature = nullptr) const;

  std::vector<Triangle> triangles_;
  std::vector<uint32_t> face_of_;
  std::vector<Node> nodes_;
};

}  // namespace polylab
