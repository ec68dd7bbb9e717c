// Registration of the mesh.* operations: clean-up and repair (OPERATIONS.md).
#include <cmath>

#include "core/mesh/measures.h"
#include "core/mesh/triangulate.h"
#include "core/ops/op_support.h"
#include "core/ops/registry.h"
#include "core/repair/clean.h"
#include "core/repair/components.h"
#include "core/repair/hole_filling.h"
#include "core/repair/normalize.h"
#include "core/repair/orientation.h"

namespace polylab {

void register_mesh_operations(Registry& r) {
  r.add({"mesh.triangulate",
         "Split polygons into triangles (least area, then best angles)",
         "Minimum-area triangulation by dynamic programming (Klincsek 1980, \"Minimal "
         "triangulations of polygonal domains\")",
         Effect::Rebuilds,
         InputKind::Mesh,
         {},
         [](Model& m, const ParamValues&, OpContext& ctx) {
           const size_t before = m.mesh.n_faces();
           triangulate(m.mesh, ctx.progress);
           ctx.figures["faces_before"] = before;
           ctx.figures["faces_after"] = m.mesh.n_faces();
         }});

  r.add({"mesh.normals",
         "Recompute vertex normals from the faces",
         "Angle-weighted vertex normals (Thürmer and Wüthrich 1998, \"Computing vertex normals "
         "from polygonal facets\")",
         Effect::Measures,
         InputKind::Mesh,
         {ParamSpec::choice(
             "weighting", {"angle", "area"}, "angle",
             "How faces around a vertex are weighted: by their corner angle or their area")},
         [](Model& m, const ParamValues& p, OpContext&) {
           compute_vertex_normals(m.mesh, p.text("weighting") == "area" ? NormalWeighting::Area
                                                                        : NormalWeighting::Angle);
         }});

  r.add({"mesh.clean",
         "Merge duplicate vertices, drop degenerate faces and unused vertices",
         "Vertex welding and degenerate-face removal, as in MeshLab's cleaning filters (Cignoni et "
         "al. 2008, \"MeshLab: an open-source mesh processing tool\")",
         Effect::Rebuilds,
         InputKind::Any,
         {ParamSpec::number(
             "merge_distance_ratio", 0.0, 0.0, 0.1,
             "Vertices closer than this are merged (0 merges only identical positions)",
             "fraction of the bbox diagonal")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           const double distance =
               p.number("merge_distance_ratio") * bounding_box(m.mesh).diagonal();
           const CleanReport report = clean_mesh(m.mesh, {distance, true, true});
           ctx.figures["merged_vertices"] = report.merged_vertices;
           ctx.figures["removed_faces"] = report.removed_faces;
           ctx.figures["removed_vertices"] = report.removed_vertices;
           ctx.figures["non_manifold_repairs"] = report.rebuild.non_manifold_edges +
                                                 report.rebuild.inconsistent_edges +
                                                 report.rebuild.non_manifold_vertices;
         }});

  r.add({"mesh.largest_component",
         "Keep only the connected component with the most faces",
         "Connected components by union-find (Tarjan 1975, \"Efficiency of a good but not linear "
         "set union algorithm\")",
         Effect::Rebuilds,
         InputKind::Mesh,
         {},
         [](Model& m, const ParamValues&, OpContext& ctx) {
           const LargestComponentReport report = keep_largest_component(m.mesh);
           ctx.figures["removed_components"] = report.removed_components;
           ctx.figures["removed_faces"] = report.removed_faces;
           ctx.figures["removed_vertices"] = report.removed_vertices;
         }});

  r.add({"mesh.flip_orientation",
         "Reverse every face (and the stored normals)",
         "Orientation of a halfedge mesh (Bærentzen et al. 2012, Guide to Computational Geometry "
         "Processing, ch. 5)",
         Effect::Reshapes,
         InputKind::Any,
         {},
         [](Model& m, const ParamValues&, OpContext&) { flip_orientation(m.mesh); }});

  r.add({"mesh.normalize",
         "Centre at the origin and scale into the unit box",
         "A similarity transform into the unit box (Bærentzen et al. 2012, Guide to Computational "
         "Geometry Processing, ch. 5)",
         Effect::Reshapes,
         InputKind::Any,
         {},
         [](Model& m, const ParamValues&, OpContext& ctx) {
           const NormalizeReport report = normalize_to_unit_box(m.mesh);
           ctx.figures["scale"] = report.scale;
           ctx.figures["center"] = {report.center.x(), report.center.y(), report.center.z()};
         },
         {},
         /*any_extent=*/true});

  r.add({"mesh.transform",
         "Apply a 4x4 (or 3x4) matrix: the pose of a model, as register.* reports it",
         "Homogeneous coordinates for rigid and affine motions (Bærentzen et al. 2012, Guide to "
         "Computational Geometry Processing, ch. 15)",
         Effect::Reshapes,
         InputKind::Any,
         {ParamSpec::text("matrix", "1 0 0 0 0 1 0 0 0 0 1 0",
                          "12 or 16 numbers, row-major (commas or spaces)")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           std::vector<double> v;
           if (!parse_numbers(p.text("matrix"), v) || (v.size() != 12 && v.size() != 16))
             throw InputError("the matrix needs 12 or 16 numbers, row-major");
           if (v.size() == 16 && (v[12] != 0 || v[13] != 0 || v[14] != 0 || v[15] != 1))
             throw InputError("the matrix's last row must be 0 0 0 1 (no projection)");
           Eigen::Matrix3d linear;
           Vec3 shift;
           for (int r3 = 0; r3 < 3; ++r3) {
             for (int c = 0; c < 3; ++c) linear(r3, c) = v[size_t(4 * r3 + c)];
             shift[r3] = v[size_t(4 * r3 + 3)];
           }
           if (!linear.allFinite() || !shift.allFinite() ||
               !(std::abs(linear.determinant()) > 1e-12))
             throw InputError("the matrix is singular or not finite");
           for (Vec3& q : m.mesh.positions()) q = linear * q + shift;
           // Normals go by the inverse transpose; a reflection also reverses the faces' turn.
           const Eigen::Matrix3d normal_map = linear.inverse().transpose();
           if (auto n = m.mesh.get_vertex_property<Vec3>("v:normal"))
             for (Vec3& q : n.vector()) q = (normal_map * q).normalized();
           if (linear.determinant() < 0) flip_orientation(m.mesh);  // keep outward faces
           ctx.figures["determinant"] = linear.determinant();
         }});

  r.add({"mesh.move_vertices",
         "Move vertices to given places: the control points dragged in the net editor",
         "Direct manipulation of a control net (Bærentzen et al. 2012, Guide to Computational "
         "Geometry Processing, ch. 6)",
         Effect::Reshapes,
         InputKind::Any,
         {ParamSpec::text("moves", "",
                          "Groups of four numbers, vertex index then x y z (commas or spaces)")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           std::vector<double> v;
           if (!parse_numbers(p.text("moves"), v) || v.size() % 4 != 0)
             throw InputError("moves are groups of four numbers: vertex index, then x y z");
           // Checked before any vertex moves, so a bad move leaves the model as it was.
           for (size_t i = 0; i < v.size(); i += 4) {
             const double index = v[i];
             if (!(index == std::floor(index)) || !std::isfinite(index))
               throw InputError("vertex indices are whole numbers");
             if (!(index >= 0 && index < double(m.mesh.vertices_size())) ||
                 m.mesh.is_deleted(VertexId(uint32_t(index))))
               throw InputError("there is no vertex " + std::to_string(int64_t(index)) +
                                "; the model has " + std::to_string(m.mesh.n_vertices()));
             if (!Vec3(v[i + 1], v[i + 2], v[i + 3]).allFinite())
               throw InputError("vertex " + std::to_string(int64_t(index)) +
                                " must move to a finite place");
           }
           for (size_t i = 0; i < v.size(); i += 4)
             m.mesh.position(VertexId(uint32_t(v[i]))) = Vec3(v[i + 1], v[i + 2], v[i + 3]);
           if (auto normals = m.mesh.get_vertex_property<Vec3>("v:normal"))
             normals.vector() = vertex_normals(m.mesh);
           ctx.figures["moved"] = v.size() / 4;
         }});

  r.add({"mesh.fill_holes",
         "Close boundary loops with refined, faired patches (Liepa 2003)",
         "Liepa 2003, \"Filling holes in meshes\" (SGP)",
         Effect::Rebuilds,
         InputKind::Mesh,
         {ParamSpec::integer(
              "max_hole_edges", 500, 3, 2000,
              "Holes with more boundary edges are left open (the cost grows as edges cubed)",
              "edges"),
          ParamSpec::boolean("refine", true,
                             "Refine the patch to the density of the surrounding mesh"),
          ParamSpec::boolean("fair", true,
                             "Smooth the patch so it blends with the surface around it")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           HoleFillingParams params;
           params.max_hole_edges = size_t(p.integer("max_hole_edges"));
           params.refine = p.boolean("refine");
           params.fair = p.boolean("fair");
           const HoleFillingReport report = fill_holes(m.mesh, params, ctx.progress);
           ctx.figures["holes_filled"] = report.holes_filled;
           ctx.figures["holes_too_large"] = report.holes_too_large;
           ctx.figures["holes_failed"] = report.holes_failed;
           ctx.figures["faces_added"] = report.faces_added;
           ctx.figures["vertices_added"] = report.vertices_added;
           ctx.add_field("filled", FieldLocation::Face);
         }});
}

}  // namespace polylab
