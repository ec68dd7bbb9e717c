// Registration of the spatial queries (OPERATIONS.md): points.knn, the k-th neighbour distance
// and the density it gives, through the k-d tree a user can see (core/spatial/point_tree.h).
#include <algorithm>
#include <cmath>

#include "core/ops/op_support.h"
#include "core/ops/registry.h"
#include "core/spatial/point_tree.h"

namespace polylab {

void register_spatial_operations(Registry& r) {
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
               if (++seen == k) {
                 const Vec3 e = points[j] - points[i];  // in one order: the same bits in wasm
                 d = std::sqrt(e.x() * e.x() + e.y() * e.y() + e.z() * e.z());
               }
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
