// embind glue over the core: marshalling in and out of typed arrays (one copy each way) and
// C++ exceptions turned into JavaScript Errors with the same message. No algorithms here.
//
// Flat boundary arrays (all little-endian typed arrays):
//   positions      Float32Array, 3 per vertex
//   normals        Float32Array, 3 per vertex
//   colors         Float32Array, 3 per vertex (RGB in [0, 1]); empty when the model has none
//   triangles      Uint32Array, 3 vertex indices per triangle (polygons triangulated for display)
//   triangleFaces  Uint32Array, for each triangle the face it belongs to
//   edges          Uint32Array, 2 vertex indices per edge (the polygon edges, for wireframes)
//   uvs            Float32Array, 2 per display-triangle corner (6 per triangle); empty without UVs
//   seams          Uint32Array, 2 vertex indices per texture-seam edge
#include <emscripten/bind.h>
#include <emscripten/val.h>
#include <malloc.h>

#include <cmath>
#include <map>
#include <memory>
#include <new>
#include <nlohmann/json.hpp>
#include <string>

#include "core/delaunay/planar_drawing.h"
#include "core/error.h"
#include "core/io/io.h"
#include "core/io/snapshot.h"
#include "core/memory_budget.h"
#include "core/mesh/build.h"
#include "core/mesh/measures.h"
#include "core/mesh/stats.h"
#include "core/mesh/triangulate.h"
#include "core/ops/boundary_schema.h"
#include "core/ops/registry.h"
#include "core/parallel/parallel_for.h"
#include "core/parametrization/atlas.h"
#include "core/samples/samples.h"
#include "core/spatial/triangle_bvh.h"
#include "core/splines/curve_drawing.h"

using emscripten::val;
using namespace polylab;

namespace {

// The Error's name tells the JavaScript wrapper which kind of failure it was.
[[noreturn]] void throw_js_error(const std::exception& e) {
  const bool out_of_memory = dynamic_cast<const std::bad_alloc*>(&e) != nullptr;
  val error = val::global("Error").new_(
      out_of_memory
          ? std::string(
                "out of memory: the browser gives this page at most 4 GB; try a smaller model")
          : std::string(e.what()));
  const char* name = "InternalError";
  if (dynamic_cast<const Cancelled*>(&e))
    name = "Cancelled";
  else if (dynamic_cast<const IoError*>(&e))
    name = "IoError";
  else if (dynamic_cast<const InputError*>(&e))
    name = "InputError";
  else if (dynamic_cast<const Error*>(&e))
    name = "PolylabError";
  else if (dynamic_cast<const std::bad_alloc*>(&e))
    name = "OutOfMemory";
  error.set("name", std::string(name));
  error.throw_();
}

// Runs f, turning any C++ exception into a JavaScript Error.
template <class F>
auto guarded(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::exception& e) {
    throw_js_error(e);
  }
}

template <class T>
val to_typed_array(const std::vector<T>& data, const char* type) {
  return val::global(type).new_(emscripten::typed_memory_view(data.size(), data.data()));
}

FileFormat format_from_name(const std::string& name) {
  return format_from_path("x." + name);
}

// Meshes alive in this module, so JavaScript tests can prove every object was deleted.
int live_meshes = 0;
bool fail_next_run_for_want_of_memory = false;  // failNextRunForWantOfMemory (tests)

// An Overlay (core/ops/overlay.h) as {boxes, segments, planes} of Float32Arrays.
val overlay_value(const Overlay& o) {
  val out = val::object();
  out.set("boxes", to_typed_array(o.boxes, "Float32Array"));
  out.set("segments", to_typed_array(o.segments, "Float32Array"));
  out.set("planes", to_typed_array(o.planes, "Float32Array"));
  return out;
}

class Mesh {
 public:
  Mesh(HalfedgeMesh mesh, BuildReport repairs) : model_{std::move(mesh), repairs} {
    model_.mesh.garbage_collection();
    ++live_meshes;
  }
  ~Mesh() { --live_meshes; }
  Mesh(const Mesh&) = delete;
  Mesh& operator=(const Mesh&) = delete;

  static Mesh* from_bytes(const val& bytes, const std::string& name) {
    return guarded([&] {
      const std::vector<uint8_t> data = emscripten::convertJSArrayToNumberVector<uint8_t>(bytes);
      BuildResult r = read_mesh(data, name);
      return new Mesh(std::move(r.mesh), r.report);
    });
  }

  /// positions: 3 numbers per vertex; offsets: face start indices into `indices` plus a final
  /// end (empty for a triangle list or a point cloud); indices: the face vertices.
  static Mesh* from_arrays(const val& positions, const val& offsets, const val& indices) {
    return guarded([&] {
      const std::vector<double> p = emscripten::convertJSArrayToNumberVector<double>(positions);
      const std::vector<uint32_t> o = emscripten::convertJSArrayToNumberVector<uint32_t>(offsets);
      const std::vector<uint32_t> v = emscripten::convertJSArrayToNumberVector<uint32_t>(indices);
      if (p.size() % 3) throw InputError("positions must hold 3 numbers per vertex");
      PolygonSoup soup;
      soup.positions.resize(p.size() / 3);
      for (size_t i = 0; i < soup.positions.size(); ++i)
        soup.positions[i] = Vec3(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
      soup.face_vertices = v;
      if (o.empty()) {
        if (v.size() % 3)
          throw InputError("without face offsets, indices must hold 3 per triangle");
        soup.face_offsets.resize(v.size() / 3 + 1);
        for (size_t f = 0; f < soup.face_offsets.size(); ++f)
          soup.face_offsets[f] = uint32_t(3 * f);
      } else {
        soup.face_offsets = o;
      }
      BuildResult r = build_mesh(soup);
      return new Mesh(std::move(r.mesh), r.report);
    });
  }

  static Mesh* from_sample(const std::string& name) {
    return guarded([&] { return new Mesh(make_sample(name), {}); });
  }

  static Mesh* from_snapshot(const val& bytes) {
    return guarded([&] {
      const std::vector<uint8_t> data = emscripten::convertJSArrayToNumberVector<uint8_t>(bytes);
      BuildResult r = read_snapshot(data);
      return new Mesh(std::move(r.mesh), r.report);
    });
  }

  Mesh* clone() const { return new Mesh(model_.mesh, model_.repairs); }
  const Model& model() const { return model_; }

  /// What the last operation drew over the model (OpResult::overlay, core/ops/overlay.h):
  /// {boxes, segments, planes}, each a Float32Array.
  val overlay() const { return overlay_value(overlay_); }

  /// What the last traced run drew at the kept step at or before decision `index`.
  val trace_overlay(double index) const {
    return guarded([&] { return overlay_value(trace_.step_at(size_t(index)).overlay); });
  }

  /// The model after decision `index` of the last traced run (a kept step's, unless the trace
  /// replays any step), as a new Mesh; null when the model does not change along the trace.
  Mesh* trace_model(double index) const {
    return guarded([&]() -> Mesh* {
      if (!trace_.model_at) return nullptr;
      const TraceStep& step = trace_.step_at(size_t(index));
      const size_t at =
          trace_.replays_any_step ? std::min(size_t(index), trace_.offered() - 1) : step.index;
      return new Mesh(trace_.model_at(at), {});
    });
  }

  /// The first point of the surface on the ray origin + t direction (t > 0), through the
  /// mesh's bounding-volume hierarchy (built at the first pick): [x, y, z, t, face], or an
  /// empty array for a miss or a model without faces.
  val pick(double ox, double oy, double oz, double dx, double dy, double dz) const {
    return guarded([&] {
      std::vector<double> out;
      if (model_.mesh.n_faces() == 0) return to_typed_array(out, "Float64Array");
      if (!bvh_) bvh_ = std::make_unique<TriangleBvh>(model_.mesh);
      const TriangleBvh::Hit hit = bvh_->raycast(Vec3(ox, oy, oz), Vec3(dx, dy, dz));
      if (std::isfinite(hit.distance))
        out = {hit.point.x(), hit.point.y(), hit.point.z(), hit.distance,
               double(bvh_->face(hit.triangle).idx())};
      return to_typed_array(out, "Float64Array");
    });
  }

  /// Runs a registered operation atomically. `params` is a JSON object; `progress(fraction,
  /// stage)` is called at most every 50 ms and cancels the run by returning true. Returns JSON
  /// {figures, fields: [{name, location}], seconds}.
  std::string run(const std::string& name, const std::string& params, val progress_callback,
                  val references) {
    return guarded([&] {
      bvh_.reset();  // the geometry may change
      overlay_ = {};
      trace_ = {};
      const Operation& op = registry().get(name);
      nlohmann::json json_params;
      try {
        json_params = params.empty() ? nlohmann::json::object() : nlohmann::json::parse(params);
      } catch (const nlohmann::json::exception&) {
        throw InputError(name + ": the parameters are not valid JSON");
      }
      const ParamValues values = op.parse(json_params);
      Progress* self = nullptr;
      const bool listen = !progress_callback.isUndefined() && !progress_callback.isNull();
      Progress progress(
          [&](double fraction, const std::string& stage) {
            if (listen && progress_callback(fraction, stage).as<bool>()) self->cancel();
          },
          nullptr, std::chrono::milliseconds(50));
      self = &progress;
      // Other models the parameters name: built-in samples, or the meshes the caller passes
      // (JavaScript object name -> Mesh, such as the page's "original" and "previous").
      std::map<std::string, Model> samples;
      ModelResolver resolver = [&](const std::string& other) -> const Model& {
        if (other.rfind("sample:", 0) == 0) {
          auto it = samples.find(other);
          if (it == samples.end())
            it = samples.emplace(other, Model{make_sample(other.substr(7)), {}}).first;
          return it->second;
        }
        if (!references.isUndefined() && !references.isNull() &&
            references.hasOwnProperty(other.c_str()))
          return references[other].as<Mesh*>(emscripten::allow_raw_pointers())->model();
        throw InputError("there is no model '" + other +
                         "' to use here; use original, previous or sample:NAME");
      };
      if (fail_next_run_for_want_of_memory) {
        fail_next_run_for_want_of_memory = false;
        throw std::bad_alloc();
      }
      OpResult result = run_operation(model_, op, values, progress, &resolver);
      std::string json = run_result_json(result).dump();  // before the trace moves out
      overlay_ = std::move(result.overlay);
      trace_ = std::move(result.trace);
      return json;
    });
  }

  /// Values of scalar field NAME, per vertex (v:NAME) or, if there is none, per face (f:NAME).
  val field(const std::string& name) const {
    return guarded([&] {
      std::vector<float> out;
      if (auto p = model_.mesh.get_vertex_property<double>("v:" + name)) {
        for (double v : p.vector()) out.push_back(float(v));
      } else if (auto q = model_.mesh.get_face_property<double>("f:" + name)) {
        for (double v : q.vector()) out.push_back(float(v));
      } else {
        throw InputError("the model has no field '" + name + "'");
      }
      return to_typed_array(out, "Float32Array");
    });
  }

  /// Values of direction field NAME (v:NAME), 3 per vertex.
  val vector_field(const std::string& name) const {
    return guarded([&] {
      auto p = model_.mesh.get_vertex_property<Vec3>("v:" + name);
      if (!p || name == "point")
        throw InputError("the model has no direction field '" + name + "'");
      std::vector<float> out;
      out.reserve(3 * p.vector().size());
      for (const Vec3& v : p.vector())
        for (int k = 0; k < 3; ++k) out.push_back(float(v[k]));
      return to_typed_array(out, "Float32Array");
    });
  }

  /// Sets scalar field NAME from one value per vertex or per face (for scripted selections).
  void set_field(const std::string& name, const val& values, const std::string& location) {
    guarded([&] {
      if (name.empty() || name.size() > 64 || name.find_first_of(" :/") != std::string::npos)
        throw InputError("a field name must be 1 to 64 characters without spaces, ':' or '/'");
      const std::vector<double> v = emscripten::convertJSArrayToNumberVector<double>(values);
      HalfedgeMesh& mesh = model_.mesh;
      if (location == "vertex") {
        if (v.size() != mesh.n_vertices())
          throw InputError("field '" + name + "' needs one value per vertex (" +
                           std::to_string(mesh.n_vertices()) + ")");
        mesh.vertex_property<double>("v:" + name).vector() = v;
      } else if (location == "face") {
        if (v.size() != mesh.n_faces())
          throw InputError("field '" + name + "' needs one value per face (" +
                           std::to_string(mesh.n_faces()) + ")");
        mesh.face_property<double>("f:" + name).vector() = v;
      } else {
        throw InputError("a field's location is 'vertex' or 'face'");
      }
      return 0;
    });
  }

  val snapshot() const {
    return guarded(
        [&] { return to_typed_array(write_snapshot(model_.mesh, model_.repairs), "Uint8Array"); });
  }

  std::string stats_json() const {
    return guarded([&] { return stats_to_json(compute_stats(model_.mesh, model_.repairs)); });
  }

  size_t vertex_count() const { return model_.mesh.n_vertices(); }
  size_t face_count() const { return model_.mesh.n_faces(); }

  val positions() const {
    std::vector<float> out;
    out.reserve(3 * model_.mesh.n_vertices());
    for (const Vec3& p : model_.mesh.positions())
      for (int k = 0; k < 3; ++k) out.push_back(float(p[k]));
    return to_typed_array(out, "Float32Array");
  }

  /// The model's own normals if it has them, else angle-weighted vertex normals.
  val normals() const {
    return guarded([&] {
      auto stored = model_.mesh.get_vertex_property<Vec3>("v:normal");
      const std::vector<Vec3> computed = stored ? std::vector<Vec3>() : vertex_normals(model_.mesh);
      const std::vector<Vec3>& normals = stored ? stored.vector() : computed;
      std::vector<float> out;
      out.reserve(3 * normals.size());
      for (const Vec3& n : normals)
        for (int k = 0; k < 3; ++k) out.push_back(float(n[k]));
      return to_typed_array(out, "Float32Array");
    });
  }

  val colors() const {
    std::vector<float> out;
    if (auto c = model_.mesh.get_vertex_property<Eigen::Vector3f>("v:color"))
      for (const auto& v : c.vector())
        for (int k = 0; k < 3; ++k) out.push_back(v[k]);
    return to_typed_array(out, "Float32Array");
  }

  /// {triangles: Uint32Array (3 per triangle), faces: Uint32Array (the model face each triangle
  /// comes from)}; polygons are triangulated for display.
  val triangulation() const {
    return guarded([&] {
      const HalfedgeMesh& mesh = model_.mesh;
      std::vector<uint32_t> triangles, faces;
      if (mesh.is_triangle_mesh() || mesh.n_faces() == 0) {
        triangles.reserve(3 * mesh.n_faces());
        faces.reserve(mesh.n_faces());
        for (FaceId f : mesh.faces()) {
          for (VertexId v : mesh.vertices(f)) triangles.push_back(v.idx());
          faces.push_back(f.idx());
        }
      } else {
        // Same vertices: triangulation adds only edges and faces. New faces copy their
        // source face's attributes, so a face property tells where each triangle came from.
        HalfedgeMesh copy = mesh;
        auto source = copy.add_face_property<uint32_t>("f:polylab_source");
        for (FaceId f : copy.faces()) source[f] = f.idx();
        Progress progress;
        triangulate(copy, progress);
        for (FaceId f : copy.faces()) {
          for (VertexId v : copy.vertices(f)) triangles.push_back(v.idx());
          faces.push_back(source[f]);
        }
      }
      val out = val::object();
      out.set("triangles", to_typed_array(triangles, "Uint32Array"));
      out.set("faces", to_typed_array(faces, "Uint32Array"));
      out.set("uvs", to_typed_array(corner_uvs(), "Float32Array"));
      return out;
    });
  }

  /// Texture seams: 2 vertex indices per edge where the corner UVs differ across it.
  val seams() const {
    return guarded([&] { return to_typed_array(uv_seam_edges(model_.mesh), "Uint32Array"); });
  }

  val edges() const {
    std::vector<uint32_t> out;
    out.reserve(2 * model_.mesh.n_edges());
    for (EdgeId e : model_.mesh.edges()) {
      out.push_back(model_.mesh.vertex(e, 0).idx());
      out.push_back(model_.mesh.vertex(e, 1).idx());
    }
    return to_typed_array(out, "Uint32Array");
  }

  /// The model in a file format named by its extension ("ply", "obj", ...).
  val export_bytes(const std::string& format, bool binary) const {
    return guarded([&] {
      const std::vector<uint8_t> bytes =
          write_mesh(model_.mesh, format_from_name(format), {binary});
      return to_typed_array(bytes, "Uint8Array");
    });
  }

 private:
  // UVs of every display-triangle corner (6 floats per triangle), empty without UVs. Polygon
  // meshes show per-vertex UVs only (their display triangles have no corners of their own).
  std::vector<float> corner_uvs() const {
    const HalfedgeMesh& mesh = model_.mesh;
    const auto htex = mesh.get_halfedge_property<Vec2>("h:texcoord");
    const auto vtex = mesh.get_vertex_property<Vec2>("v:texcoord");
    std::vector<float> out;
    if (mesh.is_triangle_mesh() && (htex || vtex)) {
      out.reserve(6 * mesh.n_faces());
      for (FaceId f : mesh.faces())
        for (HalfedgeId h : mesh.halfedges(f)) {
          const Vec2 t = htex ? htex[h] : vtex[mesh.to_vertex(h)];
          out.push_back(float(t.x()));
          out.push_back(float(t.y()));
        }
    }
    return out;
  }

  Model model_;
  mutable std::unique_ptr<TriangleBvh> bvh_;  // for picking, built when first asked
  Overlay overlay_;                           // the last run's (OpResult::overlay)
  Trace trace_;                               // and its trace, when traced
};

// The registry's parser on the web's behalf (forms, links, scripts), so parameters are checked
// by one implementation. `given` is a JSON object; as_text reads its values as the text of a
// form or a link (every value a string), else as JSON values. Returns every parameter's value,
// defaults filled in, as JSON.
std::string parse_params(const std::string& operation, const std::string& given, bool as_text) {
  return guarded([&] {
    const Operation& op = registry().get(operation);
    nlohmann::json object;
    try {
      object = given.empty() ? nlohmann::json::object() : nlohmann::json::parse(given);
    } catch (const nlohmann::json::exception&) {
      throw InputError(operation + ": the parameters are not valid JSON");
    }
    if (!as_text) return op.parse(object).to_json().dump();
    if (!object.is_object()) throw InputError(operation + ": parameters must be NAME: text");
    std::vector<std::pair<std::string, std::string>> pairs;
    for (auto it = object.begin(); it != object.end(); ++it) {
      if (!it.value().is_string())
        throw InputError(operation + ": parameter '" + it.key().substr(0, 64) + "' must be text");
      pairs.emplace_back(it.key(), it.value().get<std::string>());
    }
    return op.parse(pairs).to_json().dump();
  });
}

}  // namespace

EMSCRIPTEN_BINDINGS(polylab) {
  using namespace emscripten;
  // WebAssembly's 32-bit heap ends at 4 GB (-sMAXIMUM_MEMORY); what operations may still
  // allocate is that less the heap in use (core/memory_budget.h).
  set_memory_budget({[] { return 4294967296.0 - double(mallinfo().uordblks); },
                     "a browser tab's 4 GB of WebAssembly memory"});
  class_<Mesh>("Mesh")
      .class_function("fromBytes", &Mesh::from_bytes, allow_raw_pointers())
      .class_function("fromArrays", &Mesh::from_arrays, allow_raw_pointers())
      .class_function("fromSample", &Mesh::from_sample, allow_raw_pointers())
      .class_function("fromSnapshot", &Mesh::from_snapshot, allow_raw_pointers())
      .function("run", &Mesh::run)
      .function("field", &Mesh::field)
      .function("vectorField", &Mesh::vector_field)
      .function("setField", &Mesh::set_field)
      .function("snapshot", &Mesh::snapshot)
      .function("clone", &Mesh::clone, allow_raw_pointers())
      .function("pick", &Mesh::pick)
      .function("overlay", &Mesh::overlay)
      .function("traceOverlay", &Mesh::trace_overlay)
      .function("traceModel", &Mesh::trace_model, allow_raw_pointers())
      .function("statsJson", &Mesh::stats_json)
      .function("vertexCount", &Mesh::vertex_count)
      .function("faceCount", &Mesh::face_count)
      .function("positions", &Mesh::positions)
      .function("normals", &Mesh::normals)
      .function("colors", &Mesh::colors)
      .function("triangulation", &Mesh::triangulation)
      .function("edges", &Mesh::edges)
      .function("seams", &Mesh::seams)
      .function("exportBytes", &Mesh::export_bytes);
  function(
      "samplesJson", +[] { return samples_json().dump(); });
  function(
      "schemaJson", +[] { return boundary_schema().dump(); });
  function("parseParams", &parse_params);
  function(
      "curveDrawingJson", +[](const std::string& request) {
        return guarded([&] { return curve_drawing_json(request); });
      });
  function(
      "planarDrawingJson", +[](const std::string& request) {
        return guarded([&] { return planar_drawing_json(request); });
      });
  function(
      "operationsJson", +[] { return operations_json().dump(); });
  function(
      "threadCount", +[] { return double(thread_count()); });
  function(
      "setThreadCount", +[](double count) { set_thread_count(count > 0 ? size_t(count) : 0); });
  function(
      "liveMeshCount", +[] { return live_meshes; });
  // Bytes malloc has handed out and not had back (the heap itself only grows): leak checks.
  function(
      "heapBytesInUse", +[] { return double(mallinfo().uordblks); });
  // A real run out of memory takes minutes to reach 4 GB; tests make the next run fail so.
  function(
      "failNextRunForWantOfMemory", +[] { fail_next_run_for_want_of_memory = true; });
}
