#include "core/ops/registry.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "core/geometry/bbox.h"

namespace polylab {

const char* input_kind_name(InputKind kind) {
  switch (kind) {
    case InputKind::Mesh:
      return "mesh";
    case InputKind::PointCloud:
      return "points";
    case InputKind::Any:
      return "any";
  }
  return "";
}

const char* effect_name(Effect effect) {
  switch (effect) {
    case Effect::Measures:
      return "measures";
    case Effect::Reshapes:
      return "reshapes";
    case Effect::Rebuilds:
      return "rebuilds";
  }
  return "";
}

std::vector<std::string> field_names(const HalfedgeMesh& mesh) {
  std::vector<std::string> names;
  for (const std::string& name : mesh.vertex_property_names()) {
    if (name.rfind("v:", 0) != 0 || name == "v:point" || name == "v:normal") continue;
    if (mesh.get_vertex_property<double>(name) || mesh.get_vertex_property<Vec3>(name))
      names.push_back(name.substr(2));
  }
  for (const std::string& name : mesh.face_property_names())
    if (name.rfind("f:", 0) == 0 && mesh.get_face_property<double>(name))
      names.push_back(name.substr(2));
  return names;
}

const Model& OpContext::model_parameter(const std::string& name) const {
  if (name.empty()) throw InputError("this operation needs another model; none was given");
  if (!resolver_ || !*resolver_)
    throw InputError("no other models are available here to use '" + name + "'");
  return (*resolver_)(name);
}

void Registry::add(Operation operation) {
  if (find(operation.name))
    throw Error("internal: operation '" + operation.name + "' registered twice");
  if (operation.description.empty() || operation.reference.empty())
    throw Error("internal: operation '" + operation.name + "' needs a description and a reference");
  for (const std::string& kept : operation.keeps) {
    bool text = false;
    for (const ParamSpec& p : operation.params) text |= p.name == kept && p.type == ParamType::Text;
    if (!text || operation.effect != Effect::Reshapes)
      throw Error("internal: " + operation.name + " keeps the field named by '" + kept +
                  "', which must be a text parameter of an operation that reshapes");
  }
  operations_.push_back(std::move(operation));
}

const Operation* Registry::find(const std::string& name) const {
  for (const Operation& op : operations_)
    if (op.name == name) return &op;
  return nullptr;
}

namespace {
// Levenshtein distance, for "did you mean" suggestions.
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}
}  // namespace

const Operation& Registry::get(const std::string& name) const {
  if (const Operation* op = find(name)) return *op;
  const Operation* closest = nullptr;
  size_t best = SIZE_MAX;
  for (const Operation& op : operations_) {
    const size_t d = edit_distance(name.substr(0, 64), op.name);
    if (d < best) {
      best = d;
      closest = &op;
    }
  }
  const bool near = closest && best <= std::max<size_t>(2, closest->name.size() / 3);
  throw InputError(
      "unknown operation '" + name.substr(0, 64) + "'" +
      (near ? "; did you mean " + closest->name + "?"
            : "; the operations reference (`polylab ops`, or R in the lab) lists them"));
}

const Registry& registry() {
  static const Registry instance = [] {
    Registry r;
    register_mesh_operations(r);
    register_curvature_operations(r);
    register_smoothing_operations(r);
    register_simplification_operations(r);
    register_parametrization_operations(r);
    register_pointcloud_operations(r);
    register_reconstruction_operations(r);
    register_registration_operations(r);
    register_subdivision_operations(r);
    register_spline_operations(r);
    register_hull_operations(r);
    register_delaunay_operations(r);
    register_spatial_operations(r);
    return r;
  }();
  return instance;
}

nlohmann::ordered_json field_summary(const HalfedgeMesh& mesh, const FieldInfo& field) {
  std::vector<double> values;
  if (field.location == FieldLocation::Vertex) {
    auto p = mesh.get_vertex_property<double>("v:" + field.name);
    if (p)
      for (VertexId v : mesh.vertices())
        if (!std::isnan(p[v])) values.push_back(p[v]);
  } else {
    auto p = mesh.get_face_property<double>("f:" + field.name);
    if (p)
      for (FaceId f : mesh.faces())
        if (!std::isnan(p[f])) values.push_back(p[f]);
  }
  nlohmann::ordered_json j;
  j["location"] = field.location == FieldLocation::Vertex ? "vertex" : "face";
  if (values.empty()) {
    j["count"] = 0;
    return j;
  }
  double sum = 0;
  for (double v : values) sum += v;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + long(mid), values.end());
  double median = values[mid];
  if (values.size() % 2 == 0)
    median = 0.5 * (median + *std::max_element(values.begin(), values.begin() + long(mid)));
  j["count"] = values.size();
  j["min"] = *std::min_element(values.begin(), values.end());
  j["max"] = *std::max_element(values.begin(), values.end());
  j["mean"] = sum / double(values.size());
  j["median"] = median;
  return j;
}

namespace {

// Removes the fields a change of geometry made stale (see Effect) and returns their names.
std::vector<std::string> drop_stale_fields(HalfedgeMesh& mesh, const Operation& operation,
                                           const ParamValues& params,
                                           const std::vector<FieldInfo>& written) {
  std::vector<std::string> dropped;
  if (operation.effect == Effect::Measures) return dropped;
  auto kept = [&](const std::string& name) {
    for (const FieldInfo& f : written)
      if (f.name == name) return true;
    if (operation.effect == Effect::Reshapes)
      for (const std::string& param : operation.keeps)
        if (params.text(param) == name) return true;
    return false;
  };
  for (const std::string& name : field_names(mesh)) {
    if (kept(name)) continue;
    mesh.remove_vertex_property("v:" + name);
    mesh.remove_face_property("f:" + name);
    dropped.push_back(name);
  }
  return dropped;
}

}  // namespace

namespace {

// Refuses a model outside the range of lengths the operations compute with (registry.h).
void check_extent(const HalfedgeMesh& mesh, const std::string& operation) {
  BoundingBox box;
  for (VertexId v : mesh.vertices()) box.add(mesh.position(v));
  const double largest = std::max(box.min.cwiseAbs().maxCoeff(), box.max.cwiseAbs().maxCoeff());
  const double extent = 2 * (0.5 * box.max - 0.5 * box.min).maxCoeff();  // halves: no overflow
  if (!(largest <= kLargestCoordinate))
    throw InputError(operation + ": the model's coordinates reach " + param_value_text(largest) +
                     ", beyond the " + param_value_text(kLargestCoordinate) +
                     " Polylab computes with (areas and volumes would overflow); bring it into "
                     "range with mesh.normalize first");
  if (extent > 0 && extent < kSmallestExtent)
    throw InputError(operation + ": the model is " + param_value_text(extent) +
                     " across, below the " + param_value_text(kSmallestExtent) +
                     " Polylab computes with (areas and volumes would vanish); bring it into "
                     "range with mesh.normalize first");
}

// The first figure that is not a finite number ("" when all are): a result is never returned
// with one, since JSON would carry it as null.
std::string non_finite_figure(const nlohmann::ordered_json& j, const std::string& path) {
  if (j.is_number_float() && !std::isfinite(j.get<double>())) return path;
  for (auto it = j.begin(); j.is_structured() && it != j.end(); ++it) {
    const std::string key = j.is_object() ? "." + it.key() : "[]";
    const std::string found = non_finite_figure(it.value(), path + key);
    if (!found.empty()) return found;
  }
  return "";
}

// A result with an infinite or undefined position or figure is an error, never a model: the
// operation overflowed or divided by zero on this input.
void check_finite_result(const HalfedgeMesh& mesh, const nlohmann::ordered_json& figures,
                         const std::string& operation) {
  for (VertexId v : mesh.vertices())
    if (!mesh.position(v).allFinite())
      throw InputError(operation + ": the result's vertex " + std::to_string(v.idx()) +
                       " is not finite (the computation overflowed on this model)");
  const std::string figure = non_finite_figure(figures, "");
  if (!figure.empty())
    throw InputError(operation + ": the figure " + figure.substr(1) +
                     " is not finite (the computation overflowed on this model)");
}

}  // namespace

OpResult run_operation(Model& model, const Operation& operation, const ParamValues& params,
                       Progress& progress, const ModelResolver* resolver) {
  const bool cloud = model.mesh.n_faces() == 0;
  if (operation.input == InputKind::Mesh && cloud)
    throw InputError(operation.name + " needs a mesh with faces; this model is a point cloud");
  if (operation.input == InputKind::PointCloud && !cloud)
    throw InputError(operation.name +
                     " works on point clouds; this model has faces (sample points from it first)");
  if (model.mesh.n_vertices() == 0) throw InputError(operation.name + ": the model is empty");
  if (!operation.any_extent) check_extent(model.mesh, operation.name);

  const auto started = std::chrono::steady_clock::now();
  Model work = model;  // the caller's model stays untouched until the operation succeeded
  OpContext context(progress, resolver);
  const auto traced = std::find_if(operation.params.begin(), operation.params.end(),
                                   [](const ParamSpec& p) { return p.name == "trace"; });
  context.trace.enabled = traced != operation.params.end() && params.boolean("trace");
  operation.run(work, params, context);
  work.mesh.garbage_collection();
  progress.step(1.0, "done");

  OpResult result;
  result.dropped_fields = drop_stale_fields(work.mesh, operation, params, context.fields());
  result.figures = std::move(context.figures);
  result.overlay = std::move(context.overlay);
  result.trace = std::move(context.trace);
  result.fields = context.fields();
  for (const FieldInfo& f : result.fields) {
    // A field's summary is reported under the field's name; a scalar figure of that name
    // would be silently overwritten, so the operation must name them apart.
    if (result.figures.contains(f.name))
      throw std::logic_error(operation.name + ": figure and field share the name " + f.name);
    result.figures[f.name] = field_summary(work.mesh, f);
  }
  check_finite_result(work.mesh, result.figures, operation.name);
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  model = std::move(work);
  return result;
}

nlohmann::ordered_json operations_json() {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const Operation& op : registry().all()) {
    nlohmann::ordered_json j;
    j["name"] = op.name;
    j["topic"] = op.topic();
    j["description"] = op.description;
    j["reference"] = op.reference;
    j["effect"] = effect_name(op.effect);
    j["input"] = input_kind_name(op.input);
    j["params"] = nlohmann::ordered_json::array();
    for (const ParamSpec& p : op.params) j["params"].push_back(param_spec_json(p));
    j["keeps"] = op.keeps;
    list.push_back(std::move(j));
  }
  return list;
}

nlohmann::ordered_json run_result_json(const OpResult& r) {
  nlohmann::ordered_json out;
  out["figures"] = r.figures;
  out["fields"] = nlohmann::ordered_json::array();
  for (const FieldInfo& f : r.fields)
    out["fields"].push_back(
        {{"name", f.name}, {"location", f.location == FieldLocation::Vertex ? "vertex" : "face"}});
  out["dropped_fields"] = r.dropped_fields;
  out["seconds"] = r.seconds;
  if (r.trace.enabled) out["trace"] = trace_json(r.trace);
  return out;
}

}  // namespace polylab
