// Registration of the spatial structures and queries (OPERATIONS.md): spatial.kdtree,
// spatial.octree and spatial.aabb_tree build a tree and hand its nodes' boxes to the view, and
// points.knn gives the k-th neighbour distance and the density, through the k-d tree a user
// can see (core/spatial/point_tree.h).
#include <algorithm>
#include <array>
#include <cmath>

#include "core/ops/op_support.h"
#include "core/ops/registry.h"
#include "core/spatial/bsp_tree.h"
#include "core/spatial/obb_tree.h"
#include "core/spatial/point_tree.h"
#include "core/spatial/triangle_bvh.h"

namespace polylab {

namespace {

// A tree's build parameters, leaf_size and max_depth, as every spatial.* structure takes them.
std::vector<ParamSpec> tree_params(int64_t leaf_size, int64_t max_depth, const char* items) {
  return {ParamSpec::integer("leaf_size", leaf_size, 1, 100000,
                             std::string("A node with more ") + items + " is split"),
          ParamSpec::integer("max_depth", max_depth, 0, 64, "Nodes this deep are not split")};
}

template <class Params>
Params read_tree_params(const ParamValues& p) {
  Params params;
  params.leaf_size = size_t(p.integer("leaf_size"));
  params.max_depth = size_t(p.integer("max_depth"));
  return params;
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
          tree_params(16, 24, "points"),
          [kind](Model& m, const ParamValues& p, OpContext& ctx) {
            PointTreeParams params = read_tree_params<PointTreeParams>(p);
            params.kind = kind;
            const PointTree tree(vertex_positions(m.mesh), params);
            for (const PointTree::Node& n : tree.nodes())
              if (n.count > 0)
                ctx.overlay.add_box(n.lo, n.hi, n.depth,
                                    n.first_child == PointTree::kNone ? Overlay::kLeaf : 0);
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

// The point nearest the middle of the points' bounding box (the first on a tie): the search
// a query operation draws unless told which.
size_t nearest_to_middle(const std::vector<Vec3>& points) {
  Vec3 lo = points[0], hi = lo;
  for (const Vec3& q : points) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  const Vec3 middle = (lo + hi) / 2;
  size_t best = 0;
  for (size_t i = 1; i < points.size(); ++i)
    if ((points[i] - middle).squaredNorm() < (points[best] - middle).squaredNorm()) best = i;
  return best;
}

// The point (an index into the tree's points) whose search a query operation draws: the
// vertex `requested`, or for -1 the one nearest the middle of the bounding box.
uint32_t drawn_query(const HalfedgeMesh& mesh, const PointTree& tree, int64_t requested,
                     const std::vector<uint32_t>& vertex) {
  if (requested < 0) return uint32_t(nearest_to_middle(tree.points()));
  const auto at = std::find(vertex.begin(), vertex.end(), uint32_t(requested));
  if (at == vertex.end())
    throw InputError("query: there is no vertex " + std::to_string(requested) + " (the model has " +
                     std::to_string(mesh.n_vertices()) + ")");
  return uint32_t(at - vertex.begin());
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
         {ParamSpec::model("other", "The model whose points look for this mesh"),
          ParamSpec::integer("query", -1, -1, 2147483647,
                             "The other model's point whose search is drawn, with the boxes it "
                             "opened (-1: the one nearest the middle of its box)")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           const Model& other = ctx.model_parameter(p.text("other"));
           const std::vector<Vec3> queries = vertex_positions(other.mesh);
           if (queries.empty())
             throw InputError("spatial.closest_point: the other model has no points");
           for (size_t i = 0; i < queries.size(); ++i)
             if (!queries[i].allFinite())
               throw InputError("spatial.closest_point: point " + std::to_string(i) +
                                " of the other model is not finite");
           const int64_t requested = p.integer("query");
           if (requested >= int64_t(queries.size()))
             throw InputError("query: the other model has no point " + std::to_string(requested) +
                              " (it has " + std::to_string(queries.size()) + ")");
           const TriangleBvh bvh(m.mesh);
           // Segments for at most this many points, evenly spread: more would hide the mesh.
           const size_t drawn = 20000, stride = (queries.size() + drawn - 1) / drawn;
           double sum2 = 0, farthest = 0;
           for (size_t i = 0; i < queries.size(); ++i) {
             if (i % 4096 == 0) ctx.progress.step(double(i) / double(queries.size()), "searching");
             const TriangleBvh::Hit hit = bvh.closest(queries[i]);
             sum2 += hit.distance * hit.distance;
             farthest = std::max(farthest, hit.distance);
             if (i % stride == 0) ctx.overlay.add_segment(queries[i], hit.point);
           }
           // The other way round: each vertex's distance to the nearest point of the other.
           const PointTree tree(queries, {});
           std::vector<double> distance(m.mesh.vertices_size(), NAN);
           for (VertexId v : m.mesh.vertices()) {
             const Vec3& q = m.mesh.position(v);
             distance[v.idx()] = std::sqrt((queries[tree.knn(q, 1)[0]] - q).squaredNorm());
           }
           store_vertex_field(m, ctx, "distance_to_other", distance);
           ctx.figures["points"] = queries.size();
           ctx.figures["rms_distance"] = std::sqrt(sum2 / double(queries.size()));
           ctx.figures["max_distance"] = farthest;
           ctx.figures["segments_drawn"] = ctx.overlay.segment_count();
           // One search drawn: the hierarchy's boxes it opened, and its segment, marked.
           const size_t query = requested >= 0 ? size_t(requested) : nearest_to_middle(queries);
           std::vector<uint32_t> visited;
           const TriangleBvh::Hit hit = bvh.closest(queries[query], &visited);
           std::vector<bool> opened(2 * bvh.size() + 1, false);
           for (uint32_t node : visited) opened[node] = true;
           for (const TriangleBvh::NodeBox& b : bvh.node_boxes())
             if (opened[b.node])
               ctx.overlay.add_box(b.min, b.max, b.depth,
                                   (b.leaf ? Overlay::kLeaf : 0) | Overlay::kMarked);
           ctx.overlay.add_segment(queries[query], hit.point, Overlay::kMarked);
           ctx.figures["query_point"] = query;
           ctx.figures["query_nodes_visited"] = visited.size();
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
             ctx.overlay.add_box(b.min, b.max, b.depth, b.leaf ? Overlay::kLeaf : 0);
             depth = std::max<size_t>(depth, b.depth);
           }
           ctx.figures["triangles"] = bvh.size();
           ctx.figures["nodes"] = ctx.overlay.box_count();
           ctx.figures["depth"] = depth;
         }});
  r.add({"spatial.bsp",
         "Binary space partition of the faces by planes (their own or across an axis), "
         "drawn plane by plane, each clipped to its cell",
         "Fuchs, Kedem and Naylor 1980, \"On visible surface generation by a priori tree "
         "structures\"; Thibault and Naylor 1987",
         Effect::Measures, InputKind::Mesh, tree_params(8, 24, "triangles"),
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           const BspTree tree(m.mesh, read_tree_params<BspTreeParams>(p));
           const std::vector<std::vector<Vec3>> polygons = tree.plane_polygons();
           for (size_t i = 0; i < polygons.size(); ++i)
             if (polygons[i].size() >= 3)
               ctx.overlay.add_polygon(polygons[i], tree.nodes()[i].depth, 0);
           const BspTree::Stats s = tree.stats();
           ctx.figures["triangles"] = tree.triangles().size();
           ctx.figures["nodes"] = s.nodes;
           ctx.figures["leaves"] = s.leaves;
           ctx.figures["depth"] = s.depth;
           ctx.figures["max_leaf_size"] = s.max_leaf_size;
           ctx.figures["mean_leaf_size"] = s.mean_leaf_size;
           // How many more references than triangles the cut ones cost.
           ctx.figures["references_per_triangle"] =
               tree.triangles().empty() ? 0.0
                                        : double(s.references) / double(tree.triangles().size());
         }});
  r.add({"spatial.obb_tree",
         "Tree of oriented bounding boxes over the faces (each along its triangles' principal "
         "axes), drawn box by box",
         "Gottschalk, Lin and Manocha 1996, \"OBBTree: a hierarchical structure for rapid "
         "interference detection\"",
         Effect::Measures, InputKind::Mesh, tree_params(8, 40, "triangles"),
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           const ObbTree tree(m.mesh, read_tree_params<ObbTreeParams>(p));
           size_t depth = 0, leaves = 0;
           // How much tighter than axis-aligned boxes: the leaves' volumes summed, both ways.
           double obb_volume = 0, aabb_volume = 0;
           for (const ObbTree::Node& n : tree.nodes()) {
             const bool leaf = n.left == ObbTree::kNone;
             ctx.overlay.add_box(
                 n.centre, {n.axis[0] * n.half.x(), n.axis[1] * n.half.y(), n.axis[2] * n.half.z()},
                 n.depth, leaf ? Overlay::kLeaf : 0);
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
          ParamSpec::integer("leaf_size", 16, 1, 1024, "Points per leaf of the k-d tree"),
          ParamSpec::integer("query", -1, -1, 2147483647,
                             "The vertex whose search is drawn (-1: the one nearest the "
                             "middle of the box)")},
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
               if (++seen == k) d = std::sqrt((points[j] - points[i]).squaredNorm());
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
           // One search drawn: the tree, the nodes it opened marked, segments to what it found.
           const uint32_t query = drawn_query(m.mesh, tree, p.integer("query"), vertex);
           visited.clear();
           const std::vector<uint32_t> found = tree.knn(points[query], k + 1, &visited);
           std::vector<bool> opened(tree.nodes().size(), false);
           for (uint32_t node : visited) opened[node] = true;
           for (size_t i = 0; i < tree.nodes().size(); ++i) {
             const PointTree::Node& n = tree.nodes()[i];
             if (n.count == 0) continue;
             ctx.overlay.add_box(n.lo, n.hi, n.depth,
                                 (n.first_child == PointTree::kNone ? Overlay::kLeaf : 0) |
                                     (opened[i] ? Overlay::kMarked : 0));
           }
           for (uint32_t j : found)
             if (j != query) ctx.overlay.add_segment(points[query], points[j], Overlay::kMarked);
           ctx.figures["query_vertex"] = vertex[query];
           ctx.figures["query_nodes_visited"] = visited.size();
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
