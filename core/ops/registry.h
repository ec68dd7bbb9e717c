// The operation registry: every algorithm Polylab offers is registered here once, with its name,
// description, input kind and parameter schema, and the CLI, the wasm bindings and the web panel
// are all generated from it (OPERATIONS.md fixes the public names).
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/mesh/build.h"
#include "core/mesh/halfedge_mesh.h"
#include "core/ops/overlay.h"
#include "core/ops/params.h"
#include "core/ops/trace.h"

namespace polylab {

/// What an operation works on: the mesh (or point cloud) and what was repaired when it was
/// loaded.
struct Model {
  HalfedgeMesh mesh;
  BuildReport repairs;
};

enum class InputKind { Mesh, PointCloud, Any };
const char* input_kind_name(InputKind kind);

enum class FieldLocation { Vertex, Face };

/// What an operation does to the model, which decides the fields still valid after it. A field
/// describes the geometry it was computed on (curvature, a distance, a density), so when the
/// geometry changes the field goes, unless the operation says it carries it over.
enum class Effect {
  Measures,  // reads the geometry and adds fields, figures, normals or UVs: every field stays
  Reshapes,  // same vertices and faces, new positions or orientation: fields are dropped but
             // those named by the parameters in Operation::keeps (a selection stays a selection)
  Rebuilds,  // new vertices or faces: every field is dropped but those the operation wrote
};
const char* effect_name(Effect effect);

/// A scalar field an operation left on the model: the double property v:NAME or f:NAME.
struct FieldInfo {
  std::string name;
  FieldLocation location = FieldLocation::Vertex;
};

/// Resolves a Model parameter (a reference or target model) to a loaded model.
using ModelResolver = std::function<const Model&(const std::string& name)>;

/// Everything a running operation may use besides its model and parameters.
class OpContext {
 public:
  OpContext(Progress& progress, const ModelResolver* resolver)
      : progress(progress), resolver_(resolver) {}

  Progress& progress;
  /// Figures the operation reports (counts, errors, times); printed by `--json`, shown in the UI.
  nlohmann::ordered_json figures = nlohmann::ordered_json::object();
  /// What the operation draws over the model (a structure's boxes, found segments).
  Overlay overlay;
  /// Its decisions in order; enabled when the operation has a `trace` parameter set true.
  Trace trace;

  /// Declares a scalar field the operation wrote into the double property v:NAME or f:NAME.
  void add_field(const std::string& name, FieldLocation location) {
    fields_.push_back({name, location});
  }
  const std::vector<FieldInfo>& fields() const { return fields_; }

  /// The model a Model parameter names; throws InputError if there is no resolver or no model.
  const Model& model_parameter(const std::string& name) const;

 private:
  const ModelResolver* resolver_;
  std::vector<FieldInfo> fields_;
};

struct Operation {
  std::string name;         // "topic.action", e.g. "smooth.taubin"
  std::string description;  // one line
  std::string reference;    // the method's source: authors, year, title (or a book section)
  Effect effect = Effect::Rebuilds;
  InputKind input = InputKind::Mesh;
  std::vector<ParamSpec> params;
  /// Runs on the model in place. It may throw; run_operation() keeps the caller's model intact.
  std::function<void(Model&, const ParamValues&, OpContext&)> run;
  /// Reshapes only: Text parameters whose value names a field that stays valid (a selection).
  std::vector<std::string> keeps = {};
  /// Runs at any extent (mesh.normalize): the way to bring a model whose coordinates are beyond
  /// kLargestCoordinate, or whose extent is below kSmallestExtent, into range.
  bool any_extent = false;

  std::string topic() const { return name.substr(0, name.find('.')); }
  ParamValues parse(const std::vector<std::pair<std::string, std::string>>& text) const {
    return ParamParser(name, params).from_text(text);
  }
  ParamValues parse(const nlohmann::json& object) const {
    return ParamParser(name, params).from_json(object);
  }
};

class Registry {
 public:
  void add(Operation operation);
  /// The operation with this name, or nullptr.
  const Operation* find(const std::string& name) const;
  /// The operation with this name; throws InputError listing close matches otherwise.
  const Operation& get(const std::string& name) const;
  const std::vector<Operation>& all() const { return operations_; }

 private:
  std::vector<Operation> operations_;
};

/// Every operation, registered once on first use (immutable afterwards).
const Registry& registry();

/// The range of lengths the operations compute with. Areas, volumes and quadrics hold squares,
/// cubes and fourth powers of lengths, which must stay within double precision (about 1e±308):
/// a model beyond this range is refused with a message instead of giving infinities or zeros.
constexpr double kLargestCoordinate = 1e50;
constexpr double kSmallestExtent = 1e-50;

struct OpResult {
  nlohmann::ordered_json figures;  // the operation's figures plus min/max/mean/median per field
  std::vector<FieldInfo> fields;
  /// Fields (scalar and direction) the model had before and lost because its geometry changed.
  std::vector<std::string> dropped_fields;
  Overlay overlay;  // OpContext::overlay
  Trace trace;      // OpContext::trace
  double seconds = 0;
};

/// Runs one operation atomically: it works on a copy and replaces `model` only on success, so
/// an error or a cancel leaves the model exactly as it was. Checks the input kind first.
OpResult run_operation(Model& model, const Operation& operation, const ParamValues& params,
                       Progress& progress, const ModelResolver* resolver = nullptr);

/// min, max, mean, median of a scalar field (NaN values ignored).
nlohmann::ordered_json field_summary(const HalfedgeMesh& mesh, const FieldInfo& field);

/// The registry as JSON: [{name, topic, description, reference, effect, input, params, keeps}].
nlohmann::ordered_json operations_json();

/// A run's result as the bindings pass it on: {figures, fields: [{name, location}],
/// dropped_fields, seconds, and trace (trace_json) when it was traced}.
nlohmann::ordered_json run_result_json(const OpResult& result);

/// The names of the model's fields: scalar fields (double properties v:NAME, f:NAME) and
/// direction fields (Vec3 properties v:NAME other than positions and normals).
std::vector<std::string> field_names(const HalfedgeMesh& mesh);

// Topic registration functions; registry.cpp calls each once.
void register_mesh_operations(Registry& registry);
void register_curvature_operations(Registry& registry);
void register_smoothing_operations(Registry& registry);
void register_simplification_operations(Registry& registry);
void register_parametrization_operations(Registry& registry);
void register_pointcloud_operations(Registry& registry);
void register_reconstruction_operations(Registry& registry);
void register_registration_operations(Registry& registry);
void register_subdivision_operations(Registry& registry);
void register_spline_operations(Registry& registry);
void register_hull_operations(Registry& registry);
void register_delaunay_operations(Registry& registry);
void register_spatial_operations(Registry& registry);

}  // namespace polylab
