// Registration of subdivide.* (OPERATIONS.md): the schemes of core/subdivision/ and the limit
// surface of Loop and Catmull-Clark.
#include <algorithm>
#include <cmath>
#include <string>

#include "core/memory_budget.h"
#include "core/mesh/measures.h"
#include "core/ops/op_support.h"
#include "core/ops/registry.h"
#include "core/subdivision/butterfly.h"
#include "core/subdivision/catmull_clark.h"
#include "core/subdivision/doo_sabin.h"
#include "core/subdivision/limit.h"
#include "core/subdivision/loop.h"
#include "core/subdivision/midpoint.h"
#include "core/subdivision/sqrt3.h"

namespace polylab {

namespace {

std::vector<ParamSpec> scheme_params() {
  return {ParamSpec::integer("levels", 1, 1, 8, "Times to subdivide (each multiplies the faces)"),
          ParamSpec::choice("boundary", {"smooth", "fixed"}, "smooth",
                            "smooth: boundaries refine as smooth curves; fixed: boundary vertices "
                            "stay where they are"),
          ParamSpec::number("crease_angle", 0.0, 0.0, 180.0,
                            "Edges sharper than this stay sharp creases (0: none)", "degrees"),
          ParamSpec::text("selection", "",
                          "Refine only the faces whose corners this vertex or face field selects "
                          "(above 0.5; empty: everywhere)"),
          ParamSpec::boolean("trace", false, "Record every level, to step through them")};
}

SubdivisionParams params_of(const HalfedgeMesh& mesh, const ParamValues& p) {
  SubdivisionParams s;
  s.selection = selection_from_field(mesh, p.text("selection"));
  s.levels = int(p.integer("levels"));
  s.boundary =
      p.text("boundary") == "fixed" ? SubdivisionBoundary::Fixed : SubdivisionBoundary::Smooth;
  s.crease_angle = p.number("crease_angle");
  return s;
}

/// InputError before any work when the result would not fit in memory (with a selection, as if
/// all its faces grew and none else).
void check_growth(const HalfedgeMesh& mesh, const SubdivisionParams& s, const char* name,
                  double first, double then) {
  double grown = double(mesh.n_faces());
  if (!s.selection.empty()) {
    const std::vector<uint8_t> faces = selected_faces(mesh, s.selection);
    grown = double(std::count(faces.begin(), faces.end(), 1));
  }
  const int levels = s.levels;
  const double faces = double(mesh.n_faces()) - grown + grown * first * std::pow(then, levels - 1);
  check_memory(name, mesh_bytes(faces) + mesh_bytes(double(mesh.n_faces())),
               std::to_string(levels) + (levels == 1 ? " level: " : " levels: ") +
                   count_text(faces) + " faces",
               "use fewer levels, or refine a selection");
}

// The refined model and the figures every scheme reports.
void adopt(Model& m, OpContext& ctx, HalfedgeMesh refined, int levels) {
  ctx.figures["levels"] = levels;
  ctx.figures["faces_before"] = m.mesh.n_faces();
  m.mesh = std::move(refined);
  ctx.figures["vertices"] = m.mesh.n_vertices();
  ctx.figures["faces"] = m.mesh.n_faces();
}

// Catmull-Clark turns an n-gon into n quads, then every quad into four.
double corners_per_face(const HalfedgeMesh& mesh) {
  double corners = 0;
  for (FaceId f : mesh.faces()) corners += double(mesh.valence(f));
  return mesh.n_faces() > 0 ? corners / double(mesh.n_faces()) : 4;
}

}  // namespace

using Scheme = HalfedgeMesh (*)(const HalfedgeMesh&, const SubdivisionParams&, Progress&);

/// A traced subdivision: the input and every level as steps, each with its model.
class LevelTrace {
 public:
  explicit LevelTrace(Trace& trace) : trace_(trace) {}
  /// The input and the levels below the last (the last is the run's own result).
  void levels_before(const HalfedgeMesh& input, const SubdivisionParams& s, Scheme subdivide) {
    offer(0, input);
    for (int level = 1; level < s.levels; ++level) {
      SubdivisionParams partial = s;
      partial.levels = level;
      Progress quiet;
      offer(level, subdivide(input, partial, quiet));
    }
  }
  void offer(int level, const HalfedgeMesh& mesh) {
    frames_.keep(size_t(level), mesh);
    trace_.offer([&] {
      TraceStep step;
      step.note = level == 0 ? "the input" : "level " + std::to_string(level);
      step.note += ": " + std::to_string(mesh.n_faces()) + " faces, " +
                   std::to_string(mesh.n_vertices()) + " vertices";
      step.values = {{"level", level}, {"faces", mesh.n_faces()}, {"vertices", mesh.n_vertices()}};
      return step;
    });
    trace_.model_at = frames_.model_at();
  }

 private:
  Trace& trace_;
  TraceFrames frames_;
};

/// A face-splitting scheme as an operation: `first` is the face growth of the first level (an
/// n-gon into n quads), `then` of every further level.
void add_scheme(Registry& r, std::string name, std::string description, std::string reference,
                Scheme subdivide, double (*first)(const HalfedgeMesh&), double then = 4) {
  const std::string op = name;
  r.add({std::move(name), std::move(description), std::move(reference), Effect::Rebuilds,
         InputKind::Mesh, scheme_params(),
         [op, subdivide, first, then](Model& m, const ParamValues& p, OpContext& ctx) {
           const SubdivisionParams s = params_of(m.mesh, p);
           check_growth(m.mesh, s, op.c_str(), first(m.mesh), then);
           LevelTrace trace(ctx.trace);
           if (ctx.trace.enabled) trace.levels_before(m.mesh, s, subdivide);
           adopt(m, ctx, subdivide(m.mesh, s, ctx.progress), s.levels);
           if (ctx.trace.enabled) trace.offer(s.levels, m.mesh);
         }});
}

double four(const HalfedgeMesh&) {
  return 4;
}

void register_subdivision_operations(Registry& r) {
  add_scheme(r, "subdivide.loop",
             "Loop subdivision of triangles (creases and boundaries as B-spline curves)",
             "Loop 1987, \"Smooth subdivision surfaces based on triangles\"; creases after Hoppe "
             "et al. 1994, \"Piecewise smooth surface reconstruction\"",
             subdivide_loop, four);
  add_scheme(r, "subdivide.catmull_clark",
             "Catmull-Clark subdivision of any polygons into quads (sharp creases and boundaries)",
             "Catmull and Clark 1978, \"Recursively generated B-spline surfaces on arbitrary "
             "topological meshes\"; creases after DeRose, Kass and Truong 1998, \"Subdivision "
             "surfaces in character animation\"",
             subdivide_catmull_clark, corners_per_face);
  add_scheme(r, "subdivide.butterfly",
             "Modified butterfly subdivision of triangles: interpolating, every vertex stays",
             "Zorin, Schröder and Sweldens 1996, \"Interpolating subdivision for meshes with "
             "arbitrary topology\"",
             subdivide_butterfly, four);
  add_scheme(
      r, "subdivide.sqrt3",
      "Kobbelt's sqrt(3) subdivision of triangles: triples the faces per level (boundaries and "
      "creases refine every second level)",
      "Kobbelt 2000, \"sqrt(3)-subdivision\" (SIGGRAPH)", subdivide_sqrt3,
      [](const HalfedgeMesh&) { return 3.0; }, 3);
  add_scheme(r, "subdivide.doo_sabin",
             "Doo-Sabin subdivision of any polygons: a face per face, edge and vertex (the dual of "
             "biquadratic B-splines; creases and boundaries as Chaikin curves)",
             "Doo and Sabin 1978, \"Behaviour of recursive division surfaces near extraordinary "
             "points\"",
             subdivide_doo_sabin, [](const HalfedgeMesh& m) {
               return double(m.n_faces() + m.n_edges() + m.n_vertices()) /
                      double(std::max<size_t>(1, m.n_faces()));
             });
  add_scheme(r, "subdivide.midpoint",
             "Midpoint subdivision: the same shape, finer (triangles 1-to-4, other polygons to "
             "quads)",
             "Linear subdivision (Bærentzen et al. 2012, Guide to Computational Geometry "
             "Processing, ch. 7)",
             subdivide_midpoint, [](const HalfedgeMesh& m) {
               return m.is_triangle_mesh() ? 4.0 : corners_per_face(m);
             });

  r.add({"subdivide.limit",
         "Move every vertex to its place on the Loop or Catmull-Clark limit surface, with the "
         "exact limit normals",
         "Limit and tangent masks from the eigen-analysis of the subdivision matrix (Halstead, "
         "Kass and DeRose 1993, \"Efficient, fair interpolation using Catmull-Clark surfaces\"; "
         "Hoppe et al. 1994 for Loop)",
         Effect::Reshapes,
         InputKind::Mesh,
         {ParamSpec::choice("scheme", {"loop", "catmull_clark"}, "loop",
                            "The surface whose limit to take (Loop: triangles; Catmull-Clark: "
                            "quads)")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           const HalfedgeMesh before = m.mesh;
           const LimitResult limit =
               limit_surface(m.mesh, p.text("scheme") == "catmull_clark" ? LimitScheme::CatmullClark
                                                                         : LimitScheme::Loop);
           m.mesh.positions() = limit.positions;
           auto normals = m.mesh.vertex_property<Vec3>("v:normal");
           normals.vector() = limit.normals;
           report_displacement(before, m.mesh, ctx);
         }});
}

}  // namespace polylab
