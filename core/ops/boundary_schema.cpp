#include "core/ops/boundary_schema.h"

#include <string>
#include <utility>
#include <vector>

namespace polylab {

namespace {

using Json = nlohmann::ordered_json;

struct Member {
  std::string name;
  Json type;
  std::string doc;
  bool optional = false;
};

Json object(const std::vector<Member>& members) {
  Json list = Json::array();
  for (const Member& m : members) {
    Json j{{"name", m.name}, {"type", m.type}};
    if (m.optional) j["optional"] = true;
    if (!m.doc.empty()) j["doc"] = m.doc;
    list.push_back(std::move(j));
  }
  return {{"object", std::move(list)}};
}
Json array(Json items) {
  return {{"array", std::move(items)}};
}
Json ref(const char* name) {
  return {{"ref", name}};
}
Json words(std::vector<std::string> choices) {
  return {{"enum", std::move(choices)}};
}
Member optional(Member m) {
  m.optional = true;
  return m;
}

}  // namespace

Json boundary_schema() {
  Json types = Json::object();
  auto add = [&](const char* name, const char* doc, Json type) {
    types[name] = {{"doc", doc}, {"type", std::move(type)}};
  };
  add("FieldLocation", "Where a scalar field's values live.", words({"vertex", "face"}));
  add("FieldInfo", "A scalar field on the model (curvature, distance, ...).",
      object({{"name", "string", ""}, {"location", ref("FieldLocation"), ""}}));
  add("BoundingBox", "Axis-aligned bounds; empty arrays for an empty model.",
      object({{"min", array("number"), "x, y, z"},
              {"max", array("number"), "x, y, z"},
              {"diagonal", "number", "length of the diagonal"}}));
  add("EdgeLengths", "Statistics of the edge lengths (model units).",
      object({{"min", "number", ""},
              {"max", "number", ""},
              {"mean", "number", ""},
              {"stddev", "number", ""}}));
  add("Attributes", "Per-vertex attributes the model carries.",
      object({{"normals", "bool", ""}, {"colors", "bool", ""}, {"texcoords", "bool", ""}}));
  add("Repairs", "What building the mesh from its file had to repair.",
      object({{"non_manifold_edges", "int", "edges with more than two faces, cut apart"},
              {"inconsistent_edges", "int", "edges whose faces disagree in orientation, cut"},
              {"non_manifold_vertices", "int", "vertices whose faces form several fans, split"},
              {"added_vertices", "int", "vertices added by those splits"},
              {"degenerate_faces", "int", "faces dropped for using a vertex twice"}}));
  add("MeshStats", "Statistics of a model, as computed by the core (core/mesh/stats.h).",
      object({{"vertices", "int", ""},
              {"edges", "int", ""},
              {"faces", "int", ""},
              {"components", "int", "connected components"},
              {"boundary_loops", "int", ""},
              {"genus", "int", "sum over the components"},
              {"euler_characteristic", "int", "V - E + F"},
              {"manifold", "bool", "false if the file needed repairs to become one"},
              {"point_cloud", "bool", "no faces"},
              {"triangle_mesh", "bool", "every face a triangle"},
              {"max_face_degree", "int", "corners of the largest face"},
              {"isolated_vertices", "int", "vertices no face uses"},
              {"bbox", ref("BoundingBox"), ""},
              {"area", "number", "surface area"},
              optional({"volume", "number", "enclosed volume, for closed meshes only"}),
              {"edge_length", ref("EdgeLengths"), ""},
              {"attributes", ref("Attributes"), ""},
              {"fields", array(ref("FieldInfo")), "scalar fields on the model"},
              {"vector_fields", array("string"), "direction fields on the vertices, by name"},
              {"repairs", ref("Repairs"), ""},
              {"warnings", array("string"),
               "what the file reader skipped or could not read (a file that ends early, unknown "
               "elements)"}}));
  add("ParamType", "The kind of value a parameter takes.",
      words({"int", "float", "bool", "choice", "text", "model"}));
  add("ParamValue", "A parameter's value.",
      {{"one_of", Json::array({"number", "bool", "string"})}});
  add("ParamInfo", "One parameter of an operation, from the core's registry.",
      object({{"name", "string", ""},
              {"type", ref("ParamType"), ""},
              {"default", ref("ParamValue"), ""},
              optional({"min", "number", "int and float only, inclusive"}),
              optional({"max", "number", "int and float only, inclusive"}),
              optional({"choices", array("string"), "choice only"}),
              optional({"unit", "string", "model units, degrees, a fraction of the diagonal..."}),
              {"help", "string", "one short sentence"}}));
  add("InputKind", "What an operation works on.", words({"mesh", "points", "any"}));
  add("Effect",
      "What an operation does to the geometry, which decides the fields that stay: measures "
      "(keeps every field), reshapes (same vertices and faces, new positions: keeps the fields "
      "named by its `keeps` parameters), rebuilds (new vertices or faces: keeps only its own).",
      words({"measures", "reshapes", "rebuilds"}));
  add("OperationInfo", "One operation of the core's registry.",
      object({{"name", "string", "topic.action"},
              {"topic", "string", ""},
              {"description", "string", "one line"},
              {"reference", "string", "the method's source: authors, year, title"},
              {"effect", ref("Effect"), ""},
              {"input", ref("InputKind"), ""},
              {"params", array(ref("ParamInfo")), ""},
              {"keeps", array("string"),
               "text parameters whose value names a field the operation keeps"}}));
  add("RunInfo", "What an operation reports besides the changed model.",
      object(
          {{"figures",
            {{"record", "json"}},
            "counts, errors and times; per produced field its min, max, mean and median"},
           {"fields", array(ref("FieldInfo")), "fields the operation wrote"},
           {"dropped_fields", array("string"),
            "fields the model had and lost because its geometry changed"},
           {"seconds", "number", ""},
           {"trace", ref("TraceInfo"), "the decisions in order, when run with trace=true", true}}));
  add("TraceStepInfo", "One decision of a traced run (core/ops/trace.h).",
      object({{"index", "int", "its number among the decisions offered"},
              {"note", "string", "the decision in words"},
              {"values", {{"record", "json"}}, "its numbers"}}));
  add("TraceInfo", "A traced run's decisions: the kept steps, evenly spread over the offered.",
      object({{"offered", "int", "decisions made; steps keeps at most 1024 of them"},
              {"replays_any_step", "bool", "the model can be shown after any offered decision"},
              {"steps", array(ref("TraceStepInfo")), ""}}));
  add("SampleInfo", "A built-in sample model.",
      object({{"name", "string", ""}, {"description", "string", ""}, {"pointCloud", "bool", ""}}));
  const Json point = array("number");  // [x, y]
  add("CurveRequest", "A control polygon for the curve editor (core/splines/curve_drawing.h).",
      object({{"kind", words({"bezier", "bspline", "nurbs"}), ""},
              {"degree", "int", "B-spline and NURBS; a Bézier curve's is points - 1"},
              {"points", array(point), "[x, y] each"},
              {"weights", array("number"), "NURBS: one per point"},
              {"t", "number", "where to show the construction, 0 to 1"},
              {"samples", "int", ""}}));
  add("CurveDrawing", "The curve of a CurveRequest and its construction at t.",
      object({{"curve", array(point), "samples + 1 points along the curve"},
              {"construction", array(array(point)),
               "de Casteljau's or de Boor's rounds at t: the acting control points down to the "
               "point"},
              {"knots", array("number"), ""},
              {"parameter", "number", "t in the curve's own range"},
              {"degree", "int", ""}}));
  const Json indices = array("int");
  add("PlanarCircle", "A circle in the plane.",
      object({{"centre", point, ""}, {"radius", "number", ""}}));
  add("PlanarRequest", "A point set for the 2D Delaunay view (core/delaunay/planar_drawing.h).",
      object({{"points", array(point), "[x, y] each"},
              {"segments", array(indices), "constraints: [i, j] point indices each"},
              {"step", "int", "the insertion step to show; -1 for the finished triangulation"},
              {"box", array("number"), "[x0, y0, x1, y1]: Voronoi cells are clipped to it"},
              {"circles", "bool", "the circumcircle of every triangle too"}}));
  add("PlanarEventKind", "A decision of the insertion with Lawson's flips.",
      words({"insert", "split_edge", "flip", "duplicate"}));
  add("PlanarEvent", "The decision at a step (core/delaunay/lawson_trace.h).",
      object({{"kind", ref("PlanarEventKind"), ""},
              {"point", "int",
               "insert, split_edge, duplicate: the point inserted; flip: the corner inside the "
               "triangle's circumcircle"},
              {"triangle", indices,
               "the triangle the point lands in, or whose circumcircle holds it; -1 is the "
               "vertex at infinity of a ghost triangle"},
              {"edge", indices, "split_edge: the edge split; flip: the edge flipped"}}));
  add("PlanarDrawing", "What the 2D Delaunay view draws for a PlanarRequest.",
      object({{"triangles", array(indices), "counter-clockwise, by point index"},
              {"constraints", array(indices), "the segments as edges, split at points on them"},
              {"circles", array(ref("PlanarCircle")), "of the triangles, if asked for"},
              {"hull", indices, "the convex hull's corners, counter-clockwise"},
              {"cells", array(array(point)), "Voronoi cells, counter-clockwise polygons"},
              {"sites", indices, "the point of each cell"},
              {"steps", "int", "decisions of the insertion with Lawson's flips"},
              {"step", "int", "the one shown; steps when finished"},
              {"inserted", "int", "points inserted by then"},
              optional({"event", ref("PlanarEvent"), "the decision at step, unless finished"}),
              optional({"circle", ref("PlanarCircle"), "the circumcircle of the event's triangle"}),
              {"note", "string", "what could not be drawn, and why"}}));
  return {{"version", 1}, {"types", std::move(types)}};
}

}  // namespace polylab
