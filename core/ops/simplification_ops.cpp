// Registration of simplify.*, optimize.*, remesh.* and measure.* (OPERATIONS.md).
#include <algorithm>
#include <cmath>
#include <memory>

#include "core/measures/distance.h"
#include "core/measures/quality.h"
#include "core/mesh/measures.h"
#include "core/mesh/operators.h"
#include "core/ops/op_support.h"
#include "core/ops/registry.h"
#include "core/remeshing/edge_flips.h"
#include "core/remeshing/isotropic_remeshing.h"
#include "core/simplification/qem_simplification.h"

namespace polylab {

namespace {
ParamSpec reference_param() {
  return ParamSpec::model(
      "reference",
      "The mesh to compare with: original (as opened), previous (before the last step), "
      "sample:NAME, or a file");
}
}  // namespace

namespace {

// simplify.qem's trace: every collapse is logged (the edge, the new position), a thousand of
// them kept as steps with the edge drawn, and the mesh at any step is the input with the
// logged collapses replayed (from the last one shown when the slider moves on).
void trace_collapses(HalfedgeMesh& mesh, QemParams& params, Trace& trace) {
  mesh.garbage_collection();  // as simplify_qem does first: the log's vertices number these
  struct Replay {
    HalfedgeMesh base, current;
    std::vector<QemCollapse> log;
    size_t done = 0;  // collapses made on current
  };
  auto replay = std::make_shared<Replay>();
  replay->base = replay->current = mesh;
  params.on_collapse = [&mesh, &trace, replay](const QemCollapse& c, size_t faces) {
    replay->log.push_back(c);
    trace.offer([&] {
      const VertexId from(c.from), to(c.to);
      TraceStep step;
      step.note = "collapse vertex " + std::to_string(from.idx()) + " into " +
                  std::to_string(to.idx()) + ": " + std::to_string(faces) + " faces left";
      step.values = {
          {"faces", faces}, {"quadric_error", c.quadric_error}, {"error_bound", c.error_bound}};
      step.overlay.add_segment(mesh.position(from), mesh.position(to), Overlay::kMarked);
      step.overlay.add_segment((mesh.position(from) + mesh.position(to)) / 2, c.position);
      return step;
    });
  };
  trace.replays_any_step = true;
  trace.model_at = [replay](size_t index) {
    const size_t want = std::min(index + 1, replay->log.size());
    if (want < replay->done) replay->current = replay->base, replay->done = 0;
    replay_collapses(replay->current, replay->log, replay->done, want);
    replay->done = want;
    HalfedgeMesh out = replay->current;
    out.garbage_collection();
    return out;
  };
}

// Vertices by valence, 0 to 12 (12: 12 or more): how regular a triangulation is.
std::vector<size_t> valence_histogram(const HalfedgeMesh& mesh) {
  std::vector<size_t> count(13, 0);
  for (VertexId v : mesh.vertices()) ++count[std::min<size_t>(12, mesh.valence(v))];
  return count;
}

// optimize.flips' trace: every flip logged (the edge), a thousand kept as steps with the old
// diagonal drawn marked and the new one plain, and the valences counted as they change; the
// mesh at any step is the input with the logged flips replayed.
void trace_flips(HalfedgeMesh& mesh, FlipParams& params, Trace& trace) {
  struct Replay {
    HalfedgeMesh base, current;
    std::vector<EdgeId> log;
    size_t done = 0;
    std::vector<size_t> valences;  // histogram, as the flips go
  };
  auto replay = std::make_shared<Replay>();
  replay->base = replay->current = mesh;
  replay->valences = valence_histogram(mesh);
  params.on_flip = [&mesh, &trace, replay](EdgeId e) {
    replay->log.push_back(e);
    const HalfedgeId h = mesh.halfedge(e, 0), o = mesh.opposite(h);
    const VertexId a = mesh.from_vertex(h), b = mesh.to_vertex(h);
    const VertexId c = mesh.to_vertex(mesh.next(h)), d = mesh.to_vertex(mesh.next(o));
    std::vector<size_t>& count = replay->valences;
    for (VertexId v : {a, b})
      --count[std::min<size_t>(12, mesh.valence(v))],
          ++count[std::min<size_t>(12, mesh.valence(v) - 1)];
    for (VertexId v : {c, d})
      --count[std::min<size_t>(12, mesh.valence(v))],
          ++count[std::min<size_t>(12, mesh.valence(v) + 1)];
    trace.offer([&] {
      TraceStep step;
      step.note = "flip edge " + std::to_string(a.idx()) + "-" + std::to_string(b.idx()) + " to " +
                  std::to_string(c.idx()) + "-" + std::to_string(d.idx());
      step.values = {{"flips", replay->log.size()}, {"valence_histogram", count}};
      step.overlay.add_segment(mesh.position(a), mesh.position(b), Overlay::kMarked);
      step.overlay.add_segment(mesh.position(c), mesh.position(d));
      return step;
    });
  };
  trace.replays_any_step = true;
  trace.model_at = [replay](size_t index) {
    const size_t want = std::min(index + 1, replay->log.size());
    if (want < replay->done) replay->current = replay->base, replay->done = 0;
    for (; replay->done < want; ++replay->done) flip(replay->current, replay->log[replay->done]);
    return replay->current;
  };
}

// remesh.isotropic's trace: every iteration a step with its splits, collapses and flips and
// the valences after it, and its mesh; then the regularization rounds as one more.
void trace_passes(IsotropicRemeshParams& params, Trace& trace) {
  auto frames = std::make_shared<TraceFrames>();
  auto before = std::make_shared<IsotropicRemeshReport>();
  params.on_pass = [&trace, frames, before](int iteration, const HalfedgeMesh& mesh,
                                            const IsotropicRemeshReport& so_far) {
    const size_t index = trace.offered();
    frames->keep(index, mesh);
    trace.offer([&] {
      TraceStep step;
      const size_t splits = so_far.splits - before->splits,
                   collapses = so_far.collapses - before->collapses,
                   flips = so_far.flips - before->flips;
      step.note = (iteration > 0 ? "iteration " + std::to_string(iteration)
                                 : std::string("regularization and thin triangles")) +
                  ": " + std::to_string(splits) + " splits, " + std::to_string(collapses) +
                  " collapses, " + std::to_string(flips) + " flips";
      step.values = {{"splits", splits},
                     {"collapses", collapses},
                     {"flips", flips},
                     {"faces", mesh.n_faces()},
                     {"valence_histogram", valence_histogram(mesh)}};
      return step;
    });
    *before = so_far;
  };
  trace.model_at = frames->model_at();  // it shares the frames kept as the run goes
}

}  // namespace

void register_simplification_operations(Registry& r) {
  r.add({"simplify.qem",
         "Quadric edge collapse (Garland-Heckbert) to a face count or an error bound",
         "Garland and Heckbert 1997, \"Surface simplification using quadric error metrics\"; "
         "untracked, in passes of independent collapses on compact arrays, as Kapoulkine's "
         "meshoptimizer",
         Effect::Rebuilds,
         InputKind::Mesh,
         {ParamSpec::integer("target_faces", 0, 0, 100000000, "Faces to keep (0: use target_ratio)",
                             "faces"),
          ParamSpec::number("target_ratio", 0.1, 0.0, 1.0,
                            "Fraction of the faces to keep (when target_faces is 0)"),
          ParamSpec::number("max_error_ratio", 0.0, 0.0, 1.0,
                            "Never move the surface more than this (0: no bound)",
                            "fraction of the bbox diagonal"),
          ParamSpec::boolean("preserve_boundary", true,
                             "Keep boundaries in place (they only lose vertices along them)"),
          ParamSpec::number("feature_angle", 0.0, 0.0, 180.0,
                            "Keep edges sharper than this as features (0: none)", "degrees"),
          ParamSpec::number("max_aspect_ratio", 0.0, 0.0, 1000.0,
                            "Refuse collapses that make triangles thinner than this (0: no cap; 1 "
                            "is equilateral)"),
          ParamSpec::choice("track_distance", {"auto", "on", "off"}, "auto",
                            "Order collapses by the measured distance to the input, not only the "
                            "quadric: closer results, 40 to 60 times slower (auto: on up to "
                            "25,000 faces)"),
          ParamSpec::boolean("trace", false,
                             "Record the collapses, to replay the mesh at any face count")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           if (!m.mesh.is_triangle_mesh())
             throw InputError("simplify.qem needs triangles; run mesh.triangulate first");
           QemParams params;
           const size_t faces = m.mesh.n_faces();
           params.target_faces =
               p.integer("target_faces") > 0
                   ? size_t(p.integer("target_faces"))
                   : size_t(std::llround(p.number("target_ratio") * double(faces)));
           const double diagonal = bounding_box(m.mesh).diagonal();
           if (p.number("max_error_ratio") > 0)
             params.max_error = p.number("max_error_ratio") * diagonal;
           params.preserve_boundary = p.boolean("preserve_boundary");
           params.feature_angle = p.number("feature_angle");
           params.max_aspect_ratio = p.number("max_aspect_ratio");
           const std::string& track = p.text("track_distance");
           params.track_distance = track == "on"    ? DistanceTracking::On
                                   : track == "off" ? DistanceTracking::Off
                                                    : DistanceTracking::Auto;
           if (ctx.trace.enabled) trace_collapses(m.mesh, params, ctx.trace);
           const QemReport report = simplify_qem(m.mesh, params, ctx.progress);
           ctx.figures["faces_before"] = report.faces_before;
           ctx.figures["faces_after"] = report.faces_after;
           ctx.figures["collapses"] = report.collapses;
           ctx.figures["max_error_ratio"] = diagonal > 0 ? report.max_error / diagonal : 0.0;
           ctx.figures["stopped_by_error"] = report.stopped_by_error;
           ctx.figures["distance_tracked"] = report.tracked;
         }});

  r.add({"optimize.flips",
         "Edge flips that improve the triangulation while keeping the shape",
         "Edge-flip optimization (Dyn, Hormann, Kim and Levin 2001, \"Optimizing 3D triangulations "
         "using discrete curvature analysis\")",
         Effect::Rebuilds,
         InputKind::Mesh,
         {ParamSpec::choice(
              "energy", {"min_angle", "valence", "dihedral"}, "min_angle",
              "min_angle: largest smallest angle (Delaunay); valence: toward 6; dihedral: "
              "smallest squared dihedral angles"),
          ParamSpec::number("max_deviation_ratio", 0.001, 0.0, 1.0,
                            "A flip may move the surface at most this far from where it was",
                            "fraction of the bbox diagonal"),
          ParamSpec::boolean("trace", false, "Record the flips, to replay the mesh at any one")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           if (!m.mesh.is_triangle_mesh())
             throw InputError("optimize.flips needs triangles; run mesh.triangulate first");
           const std::string& energy = p.text("energy");
           FlipParams params;
           params.energy = energy == "valence"    ? FlipEnergy::Valence
                           : energy == "dihedral" ? FlipEnergy::Dihedral
                                                  : FlipEnergy::MinAngle;
           params.max_deviation = p.number("max_deviation_ratio") * bounding_box(m.mesh).diagonal();
           if (ctx.trace.enabled) trace_flips(m.mesh, params, ctx.trace);
           const FlipReport report = optimize_flips(m.mesh, params, ctx.progress);
           ctx.figures["flips"] = report.flips;
           ctx.figures["energy_before"] = report.energy_before;
           ctx.figures["energy_after"] = report.energy_after;
         }});

  r.add({"remesh.isotropic",
         "Isotropic remeshing (Botsch-Kobbelt): even edge lengths, valence 6, on the surface",
         "Botsch and Kobbelt 2004, \"A remeshing approach to multiresolution modeling\"",
         Effect::Rebuilds,
         InputKind::Mesh,
         {ParamSpec::number("edge_length_ratio", 0.01, 0.0005, 0.5, "Target edge length",
                            "fraction of the bbox diagonal"),
          ParamSpec::integer("iterations", 10, 1, 100, "Split, collapse, flip and relax rounds"),
          ParamSpec::number("feature_angle", 60.0, 0.0, 180.0,
                            "Keep edges sharper than this as features (0: none)", "degrees"),
          ParamSpec::boolean("trace", false,
                             "Record every iteration: its splits, collapses, flips, valences "
                             "and mesh")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           if (!m.mesh.is_triangle_mesh())
             throw InputError("remesh.isotropic needs triangles; run mesh.triangulate first");
           IsotropicRemeshParams params;
           params.target_edge_length =
               p.number("edge_length_ratio") * bounding_box(m.mesh).diagonal();
           params.iterations = int(p.integer("iterations"));
           params.feature_angle = p.number("feature_angle");
           if (ctx.trace.enabled) trace_passes(params, ctx.trace);
           const IsotropicRemeshReport report = remesh_isotropic(m.mesh, params, ctx.progress);
           ctx.figures["target_edge_length"] = params.target_edge_length;
           ctx.figures["mean_edge_length"] = edge_length_stats(m.mesh).mean;
           ctx.figures["splits"] = report.splits;
           ctx.figures["collapses"] = report.collapses;
           ctx.figures["flips"] = report.flips;
           ctx.figures["feature_edges"] = report.feature_edges;
           ctx.figures["corners"] = report.corners;
         }});

  r.add({"measure.distance",
         "Hausdorff and RMS distance to another mesh (Metro-style sampling)",
         "Cignoni, Rocchini and Scopigno 1998, \"Metro: measuring error on simplified surfaces\"",
         Effect::Measures,
         InputKind::Mesh,
         {reference_param(), ParamSpec::integer("samples", 100000, 1000, 10000000,
                                                "Points sampled on each surface", "points")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           const Model& reference = ctx.model_parameter(p.text("reference"));
           const DistanceReport d = mesh_distance(m.mesh, reference.mesh,
                                                  {size_t(p.integer("samples")), 1}, ctx.progress);
           const double diag = d.diagonal > 0 ? d.diagonal : 1;
           ctx.figures["hausdorff_ratio"] = d.hausdorff / diag;
           ctx.figures["rms_ratio"] = d.rms / diag;
           ctx.figures["forward_hausdorff_ratio"] = d.forward.max / diag;
           ctx.figures["forward_rms_ratio"] = d.forward.rms / diag;
           ctx.figures["backward_hausdorff_ratio"] = d.backward.max / diag;
           ctx.figures["backward_rms_ratio"] = d.backward.rms / diag;
           ctx.figures["diagonal"] = d.diagonal;
           store_vertex_field(m, ctx, "distance", d.vertex_distance);
         }});

  r.add({"measure.quality",
         "Triangle quality (minimum angle, aspect ratio) and valence figures",
         "Triangle shape measures (Shewchuk 2002, \"What is a good linear finite element?\")",
         Effect::Measures,
         InputKind::Mesh,
         {},
         [](Model& m, const ParamValues&, OpContext& ctx) {
           const QualityReport q = mesh_quality(m.mesh);
           ctx.figures["min_angle"] = q.min_angle;
           ctx.figures["mean_min_angle"] = q.mean_min_angle;
           ctx.figures["max_aspect_ratio"] = q.max_aspect_ratio;
           ctx.figures["degenerate_faces"] = q.degenerate_faces;
           ctx.figures["interior_valence6"] = q.interior_valence6;
           ctx.figures["min_angle_histogram"] = q.min_angle_histogram;
           ctx.figures["valence_histogram"] = q.valence_histogram;
           store_face_field(m, ctx, "triangle_min_angle", q.face_min_angle);
           store_face_field(m, ctx, "triangle_aspect_ratio", q.face_aspect_ratio);
         }});
}

}  // namespace polylab
