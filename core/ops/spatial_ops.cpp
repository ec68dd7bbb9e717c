// Registration of the spatial structures and queries (OPERATIONS.md): spatial.kdtree,
// spatial.octree and spatial.aabb_tree build a tree and hand its nodes' boxes to the view, and
// points.knn gives the k-th neighbour distance and the density, through the k-d tree a user
// can see (core/spatial/point_tree.h).
#include <algorithm>
#include <array>
#include <cmath>

#include "core/geometry/ordered_sums.h"

#include "core/ops/op_support.h"
#include "core/ops/registry.h"
#include "core/spatial/obb_tree.h"
#include "core/spatial/point_tree.h"
#include "core/spatial/triangle_bvh.h"

namespace polylab {

namespace {

// A box for the view (OpContext::boxes): its centre and half axes.
void add_box(std::vector<float>& boxes, const Vec3& centre, const std::array<Vec3, 3>& half_axes,
             uint32_t depth, bool leaf) {
  for (int k = 0; k < 3; ++k) boxes.push_back(float(centre[k]));
  for (const Vec3& a : half_axes)
    for (int k = 0; k < 3; ++k) boxes.push_back(float(a[k]));
  boxes.push_back(float(depth));
  boxes.push_back(leaf ? 1.0f : 0.0f);
}

void add_box(std::vector<float>& boxes, const Vec3& lo, const Vec3& hi, uint32_t depth, bool leaf) {
  const Vec3 half = (hi - lo) / 2;
  add_box(boxes, (lo + hi) / 2, {Vec3(half.x(), 0, 0), Vec3(0, half.y(), 0), Vec3(0, 0, half.z())},
          depth, leaf);
}

std::vector<Vec3> vertex_positions(const HalfedgeMesh& mesh) {
  std::vector<Vec3> points;
  for (VertexId v : mesh.vertices()) points.push_back(mesh.position(v));
  return points;
}

// spatial.kdtree and spatial.octree: the tree over the vertices, its nodes as boxes.
Operation point_tree_operation(const char* name, PointTreeKind kind) {
  const bool kd = kind == PointTreeKind::KdTree;
  return {name,
          kd ? "k-d tree over the vertices (median splits on the longest side), drawn box by box"
             : "Octree over the vertices (cubes split in eight), drawn box by box",
          kd ? "Bentley 1975, \"Multidimensional binary search trees used for associative "
               "searching\"; Baerentzen et al. 2012, ch. 12"
             : "Meagher 1982, \"Geometric modeling using octree encoding\"; Baerentzen et al. "
               "2012, ch. 12",
          Effect::Measures,
          InputKind::Any,
          {ParamSpec::integer("leaf_size", 16, 1, 100000, "A node with more points is split"),
           ParamSpec::integer("max_depth", 24, 0, 64, "Nodes this deep are not split")},
          [kind](Model& m, const ParamValues& p, OpContext& ctx) {
            PointTreeParams params;
            params.kind = kind;
            params.leaf_size = size_t(p.integer("leaf_size"));
            params.max_depth = size_t(p.integer("max_depth"));
            const PointTree tree(vertex_positions(m.mesh), params);
            for (const PointTree::Node& n : tree.nodes())
              if (n.count > 0)
                add_box(ctx.boxes, n.lo, n.hi, n.depth, n.first_child == PointTree::kNone);
            const TreeStats s = tree.stats();
            ctx.figures["points"] = tree.points().size();
            ctx.figures["nodes"] = s.nodes;
            ctx.figures["leaves"] = s.leaves;
            ctx.figures["empty_leaves"] = s.empty_leaves;
            ctx.figures["depth"] = s.depth;
            ctx.figures["max_leaf_size"] = s.max_leaf_size;
            ctx.figures["mean_leaf_size"] = s.mean_leaf_size;
          }};
}

}  // namespace

void register_spatial_operations(Registry& r) {
  r.add({"spatial.closest_point",
         "For every point of another model, the closest point on this mesh (drawn as segments); "
         "and each vertex's distance to the other model",
         "Baerentzen et al. 2012, Guide to Computational Geometry Processing, ch. 12 (closest "
         "points by a bounding-volume hierarchy)",
         Effect::Measures,
         InputKind::Mesh,
         {ParamSpec::model("other", "The model whose points look for this mesh")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           const Model& other = ctx.model_parameter(p.text("other"));
           const std::vector<Vec3> queries = vertex_positions(other.mesh);
           if (queries.empty())
             throw InputError("spatial.closest_point: the other model has no points");
           for (size_t i = 0; i < queries.size(); ++i)
             if (!queries[i].allFinite())
               throw InputError("spatial.closest_point: point " + std::to_string(i) +
                                " of the other model is not finite");
           const TriangleBvh bvh(m.mesh);
           // Segments for at most this many points, evenly spread: more would hide the mesh.
           const size_t drawn = 20000, stride = (queries.size() + drawn - 1) / drawn;
           double sum2 = 0, farthest = 0;
           for (size_t i = 0; i < queries.size(); ++i) {
             if (i % 4096 == 0) ctx.progress.step(double(i) / double(queries.size()), "searching");
             const TriangleBvh::Hit hit = bvh.closest(queries[i]);
             sum2 += hit.distance * hit.distance;
             farthest = std::max(farthest, hit.distance);
             if (i % stride == 0)
               for (const Vec3& end : {queries[i], hit.point})
                 for (int k = 0; k < 3; ++k) ctx.segments.push_back(float(end[k]));
           }
           // The other way round: each vertex's distance to the nearest point of the other.
           const PointTree tree(queries, {});
           std::vector<double> distance(m.mesh.vertices_size(), NAN);
           for (VertexId v : m.mesh.vertices()) {
             const Vec3& q = m.mesh.position(v);
             distance[v.idx()] = std::sqrt(ordered_distance2(queries[tree.knn(q, 1)[0]], q));
           }
           store_vertex_field(m, ctx, "distance_to_other", distance);
           ctx.figures["points"] = queries.size();
           ctx.figures["rms_distance"] = std::sqrt(sum2 / double(queries.size()));
           ctx.figures["max_distance"] = farthest;
           ctx.figures["segments_drawn"] = ctx.segments.size() / 6;
         }});
  r.add(point_tree_operation("spatial.kdtree", PointTreeKind::KdTree));
  r.add(point_tree_operation("spatial.octree", PointTreeKind::Octree));
  r.add({"spatial.aabb_tree",
         "Bounding-volume hierarchy of axis-aligned boxes over the faces (the one picking, "
         "distances and remeshing use), drawn box by box",
         "Baerentzen et al. 2012, Guide to Computational Geometry Processing, ch. 12",
         Effect::Measures,
         InputKind::Mesh,
         {},
         [](Model& m, const ParamValues&, OpContext& ctx) {
           const TriangleBvh bvh(m.mesh);
           size_t depth = 0;
           for (const TriangleBvh::NodeBox& b : bvh.node_boxes()) {
             add_box(ctx.boxes, b.min, b.max, b.depth, b.leaf);
             depth = std::max<size_t>(depth, b.depth);
           }
           ctx.figures["triangles"] = bvh.size();
           ctx.figures["nodes"] = ctx.boxes.size() / 14;
           ctx.figures["depth"] = depth;
         }});
  r.add({"spatial.obb_tree",
         "Tree of oriented bounding boxes over the faces (each along its triangles' principal "
         "axes), drawn box by box",
         "Gottschalk, Lin and Manocha 1996, \"OBBTree: a hierarchical structure for rapid "
         "interference detection\"",
         Effect::Measures,
         InputKind::Mesh,
         {ParamSpec::integer("leaf_size", 8, 1, 100000, "A node with more triangles is split"),
          ParamSpec::integer("max_depth", 40, 0, 64, "Nodes this deep are not split")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           ObbTreeParams params;
           params.leaf_size = size_t(p.integer("leaf_size"));
           params.max_depth = size_t(p.integer("max_depth"));
           const ObbTree tree(m.mesh, params);
           size_t depth = 0, leaves = 0;
           // How much tighter than axis-aligned boxes: the leaves' volumes summed, both ways.
           double obb_volume = 0, aabb_volume = 0;
           for (const ObbTree::Node& n : tree.nodes()) {
             const bool leaf = n.left == ObbTree::kNone;
             add_box(ctx.boxes, n.centre,
                     {n.axis[0] * n.half.x(), n.axis[1] * n.half.y(), n.axis[2] * n.half.z()},
                     n.depth, leaf);
             depth = std::max<size_t>(depth, n.depth);
             if (!leaf) continue;
             ++leaves;
             obb_volume += 8 * n.half.x() * n.half.y() * n.half.z();
             Vec3 extent = Vec3::Zero();  // the axis-aligned box around the oriented one
             for (int k = 0; k < 3; ++k) extent += (n.axis[size_t(k)] * n.half[k]).cwiseAbs();
             aabb_volume += 8 * extent.x() * extent.y() * extent.z();
           }
           ctx.figures["triangles"] = tree.size();
           ctx.figures["nodes"] = tree.nodes().size();
           ctx.figures["leaves"] = leaves;
           ctx.figures["depth"] = depth;
           ctx.figures["leaf_volume_vs_aabb"] = aabb_volume > 0 ? obb_volume / aabb_volume : 1.0;
         }});
  r.add({"points.knn",
         "Distance to the k-th nearest neighbour of every vertex, and the density it gives",
         "Bentley 1975, \"Multidimensional binary search trees used for associative "
         "searching\"; Baerentzen et al. 2012, Guide to Computational Geometry Processing, "
         "ch. 12",
         Effect::Measures,
         InputKind::Any,
         {ParamSpec::integer("k", 8, 1, 200, "Neighbours counted (the point itself is not one)"),
          ParamSpec::integer("leaf_size", 16, 1, 1024, "Points per leaf of the k-d tree")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           const size_t k = size_t(p.integer("k"));
           std::vector<Vec3> points;
           std::vector<uint32_t> vertex;  // the vertex of each point
           for (VertexId v : m.mesh.vertices()) {
             points.push_back(m.mesh.position(v));
             vertex.push_back(v.idx());
           }
           if (points.size() < k + 1)
             throw InputError("points.knn with k = " + std::to_string(k) + " needs at least " +
                              std::to_string(k + 1) + " points; the model has " +
                              std::to_string(points.size()));
           PointTreeParams params;
           params.leaf_size = size_t(p.integer("leaf_size"));
           const PointTree tree(points, params);
           std::vector<double> distance(m.mesh.vertices_size(), NAN),
               density(m.mesh.vertices_size(), NAN);
           size_t visited_total = 0;
           std::vector<uint32_t> visited;
           // Queried leaf by leaf: neighbouring queries open the same nodes.
           for (size_t n = 0; n < tree.order().size(); ++n) {
             const uint32_t i = tree.order()[n];
             if (n % 4096 == 0) ctx.progress.step(double(n) / double(points.size()), "searching");
             visited.clear();
             const std::vector<uint32_t> near = tree.knn(points[i], k + 1, &visited);
             visited_total += visited.size();
             // The k-th neighbour other than the point itself (a copy of it counts).
             size_t seen = 0;
             double d = 0;
             for (uint32_t j : near) {
               if (j == i) continue;
               if (++seen == k) d = std::sqrt(ordered_distance2(points[j], points[i]));
             }
             distance[vertex[i]] = d;
             // Points per unit area of a sampled surface: k in the disc of radius d.
             if (d > 0) density[vertex[i]] = double(k) / (M_PI * d * d);
           }
           // Where k copies sit at one place the density has no bound: the densest elsewhere.
           double densest = 0;
           size_t coincident = 0;
           for (double x : density)
             if (std::isfinite(x)) densest = std::max(densest, x);
           for (VertexId v : m.mesh.vertices())
             if (!std::isfinite(density[v.idx()])) density[v.idx()] = densest, ++coincident;
           store_vertex_field(m, ctx, "knn_distance", distance);
           store_vertex_field(m, ctx, "density", density);
           const TreeStats stats = tree.stats();
           ctx.figures["points"] = points.size();
           ctx.figures["k"] = k;
           ctx.figures["tree_nodes"] = stats.nodes;
           ctx.figures["tree_depth"] = stats.depth;
           ctx.figures["mean_leaf_size"] = stats.mean_leaf_size;
           ctx.figures["nodes_visited_per_query"] = double(visited_total) / double(points.size());
           ctx.figures["coincident_points"] = coincident;
         }});
}

}  // namespace polylab
