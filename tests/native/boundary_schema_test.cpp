// The JSON that crosses the wasm boundary against the schema the web types are generated from
// (core/ops/boundary_schema.h): every key a writer produces is declared with its type, and
// every key declared as required is produced, for models of every kind.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "core/io/io.h"
#include "core/mesh/stats.h"
#include "core/ops/boundary_schema.h"
#include "core/ops/registry.h"
#include "core/samples/samples.h"
#include "test_util.h"

using namespace polylab;

namespace {

using Json = nlohmann::json;

// Appends "PATH: what is wrong" for every way `value` differs from `type`.
void check(const Json& types, const Json& type, const Json& value, const std::string& path,
           std::vector<std::string>& errors) {
  auto fail = [&](const std::string& what) { errors.push_back(path + ": " + what); };
  if (type.is_string()) {
    const std::string t = type;
    const bool ok = t == "json" || (t == "int" && value.is_number_integer()) ||
                    (t == "number" && value.is_number()) || (t == "bool" && value.is_boolean()) ||
                    (t == "string" && value.is_string());
    if (!ok) fail("expected " + t + ", got " + value.dump().substr(0, 60));
    return;
  }
  if (type.contains("ref")) {
    const std::string name = type["ref"];
    if (!types.contains(name)) return fail("the schema has no type " + name);
    return check(types, types[name]["type"], value, path, errors);
  }
  if (type.contains("enum")) {
    for (const Json& word : type["enum"])
      if (value == word) return;
    return fail("not one of " + type["enum"].dump() + ": " + value.dump().substr(0, 60));
  }
  if (type.contains("one_of")) {
    for (const Json& option : type["one_of"]) {
      std::vector<std::string> local;
      check(types, option, value, path, local);
      if (local.empty()) return;
    }
    return fail("matches none of " + type["one_of"].dump());
  }
  if (type.contains("array")) {
    if (!value.is_array()) return fail("expected an array");
    for (size_t i = 0; i < value.size(); ++i)
      check(types, type["array"], value[i], path + "[" + std::to_string(i) + "]", errors);
    return;
  }
  if (type.contains("record")) {
    if (!value.is_object()) return fail("expected an object");
    for (auto it = value.begin(); it != value.end(); ++it)
      check(types, type["record"], it.value(), path + "." + it.key(), errors);
    return;
  }
  if (!value.is_object()) return fail("expected an object");
  std::set<std::string> declared;
  for (const Json& member : type["object"]) {
    const std::string name = member["name"];
    declared.insert(name);
    if (value.contains(name))
      check(types, member["type"], value[name], path + "." + name, errors);
    else if (!member.value("optional", false))
      fail("missing '" + name + "'");
  }
  for (auto it = value.begin(); it != value.end(); ++it)
    if (!declared.count(it.key())) fail("'" + it.key() + "' is not in the schema");
}

std::vector<std::string> errors_of(const std::string& type_name, const Json& value) {
  const Json schema = Json::parse(boundary_schema().dump());
  std::vector<std::string> errors;
  check(schema["types"], Json{{"ref", type_name}}, value, type_name, errors);
  return errors;
}

#define EXPECT_CONFORMS(type_name, value)                            \
  do {                                                               \
    const auto errors = errors_of(type_name, value);                 \
    EXPECT_TRUE(errors.empty()) << ::testing::PrintToString(errors); \
  } while (0)

Json stats_of(const HalfedgeMesh& mesh, const BuildReport& report = {}) {
  return Json::parse(stats_to_json(compute_stats(mesh, report)));
}

}  // namespace

TEST(BoundarySchema, StatsOfEveryKindOfModelConform) {
  EXPECT_CONFORMS("MeshStats", stats_of(make_icosphere(1.0, 2)));  // closed: has a volume
  EXPECT_CONFORMS("MeshStats", stats_of(make_sample("points-bunny")));
  EXPECT_CONFORMS("MeshStats", stats_of(HalfedgeMesh()));  // empty: empty bounds
  // A file that needs repairs and gives warnings, with a polygon and an open boundary.
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 0.5 0.5 -1\nl 1 2\n"
      "f 1 2 3 4\nf 1 2 5\nf 2 1 6\nf 1 2 6\n";
  const BuildResult repaired = read_mesh(std::vector<uint8_t>(obj.begin(), obj.end()), "x.obj");
  ASSERT_FALSE(repaired.report.warnings.empty());
  ASSERT_FALSE(repaired.report.manifold());
  EXPECT_CONFORMS("MeshStats", stats_of(repaired.mesh, repaired.report));
  // Scalar and direction fields.
  Model model{make_icosphere(1.0, 3), {}};
  run_op(model, "curvature.principal");
  const Json stats = stats_of(model.mesh);
  ASSERT_FALSE(stats["fields"].empty());
  ASSERT_FALSE(stats["vector_fields"].empty());
  EXPECT_CONFORMS("MeshStats", stats);
}

TEST(BoundarySchema, TheCatalogueResultsAndSamplesConform) {
  const Json ops = Json::parse(operations_json().dump());
  ASSERT_EQ(ops.size(), registry().all().size());
  for (const Json& op : ops) EXPECT_CONFORMS("OperationInfo", op);
  for (const Json& sample : Json::parse(samples_json().dump()))
    EXPECT_CONFORMS("SampleInfo", sample);
  Model model{make_icosphere(1.0, 3), {}};
  const Json measured = Json::parse(run_result_json(run_op(model, "curvature.mean")).dump());
  ASSERT_EQ(measured["fields"].size(), 1u);
  EXPECT_CONFORMS("RunInfo", measured);
  const Json remeshed = Json::parse(run_result_json(run_op(model, "remesh.isotropic")).dump());
  ASSERT_EQ(remeshed["dropped_fields"], Json::array({"mean_curvature"}));
  EXPECT_CONFORMS("RunInfo", remeshed);
}

TEST(BoundarySchema, TheCheckFindsAKeyThatDiffers) {
  // The check itself: a renamed, a missing and a mistyped key are each found.
  Json stats = stats_of(make_icosphere(1.0, 1));
  ASSERT_TRUE(errors_of("MeshStats", stats).empty());
  Json renamed = stats;
  renamed["boundaryLoops"] = renamed["boundary_loops"];
  renamed.erase("boundary_loops");
  EXPECT_EQ(errors_of("MeshStats", renamed),
            (std::vector<std::string>{"MeshStats: missing 'boundary_loops'",
                                      "MeshStats: 'boundaryLoops' is not in the schema"}));
  Json mistyped = stats;
  mistyped["bbox"]["diagonal"] = "1.7";
  EXPECT_EQ(errors_of("MeshStats", mistyped).size(), 1u);
  Json unknown_enum = Json::parse(operations_json().dump())[0];
  unknown_enum["effect"] = "moves";
  EXPECT_EQ(errors_of("OperationInfo", unknown_enum).size(), 1u);
}
