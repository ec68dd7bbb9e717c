// Registration of the curvature.* operations (OPERATIONS.md).
#include <cmath>

#include "core/curvature/gaussian_curvature.h"
#include "core/curvature/mean_curvature.h"
#include "core/curvature/principal_curvature.h"
#include "core/ops/op_support.h"
#include "core/ops/registry.h"

namespace polylab {

void register_curvature_operations(Registry& r) {
  r.add({"curvature.mean",
         "Mean curvature field from the cotangent Laplace-Beltrami operator",
         "Meyer, Desbrun, Schröder and Barr 2003, \"Discrete differential-geometry operators for "
         "triangulated 2-manifolds\"",
         Effect::Measures,
         InputKind::Mesh,
         {},
         [](Model& m, const ParamValues&, OpContext& ctx) {
           HalfedgeMesh storage;
           const HalfedgeMesh& tri = triangles_of(m.mesh, storage, ctx.progress);
           store_vertex_field(m, ctx, "mean_curvature", mean_curvature(tri, ctx.progress));
         }});

  r.add({"curvature.gaussian",
         "Gaussian curvature field from the angle defect (and the Gauss-Bonnet total)",
         "Meyer, Desbrun, Schröder and Barr 2003, \"Discrete differential-geometry operators for "
         "triangulated 2-manifolds\" (angle defect)",
         Effect::Measures,
         InputKind::Mesh,
         {},
         [](Model& m, const ParamValues&, OpContext& ctx) {
           HalfedgeMesh storage;
           const HalfedgeMesh& tri = triangles_of(m.mesh, storage, ctx.progress);
           const GaussianCurvature k = gaussian_curvature(tri, ctx.progress);
           ctx.figures["total_angle_defect"] = k.total_angle_defect;
           ctx.figures["euler_characteristic_from_curvature"] = k.total_angle_defect / (2 * M_PI);
           store_vertex_field(m, ctx, "gaussian_curvature", k.values);
         }});

  r.add({"curvature.principal",
         "Principal curvatures and directions, shape index and curvedness (quadric fit)",
         "Goldfeather and Interrante 2004, \"A novel cubic-order algorithm for approximating "
         "principal direction vectors\"; Bærentzen et al. 2012, sec. 8.4",
         Effect::Measures,
         InputKind::Mesh,
         {ParamSpec::integer("ring", 2, 1, 5, "Rings of neighbours each local quadric is fitted to",
                             "rings")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           HalfedgeMesh storage;
           const HalfedgeMesh& tri = triangles_of(m.mesh, storage, ctx.progress);
           const PrincipalCurvatures k =
               principal_curvatures(tri, {int(p.integer("ring"))}, ctx.progress);
           std::vector<double> index(k.k_max.size()), bend(k.k_max.size());
           for (size_t i = 0; i < index.size(); ++i) {
             index[i] = shape_index(k.k_max[i], k.k_min[i]);
             bend[i] = curvedness(k.k_max[i], k.k_min[i]);
           }
           store_vertex_field(m, ctx, "principal_max", k.k_max);
           store_vertex_field(m, ctx, "principal_min", k.k_min);
           store_vertex_field(m, ctx, "shape_index", index);
           store_vertex_field(m, ctx, "curvedness", bend);
           m.mesh.vertex_property<Vec3>("v:principal_direction_max").vector() = k.direction_max;
           m.mesh.vertex_property<Vec3>("v:principal_direction_min").vector() = k.direction_min;
         }});
}

}  // namespace polylab
