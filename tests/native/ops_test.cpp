// The operation registry: names and schemas, parameter validation, atomic execution.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "core/mesh/build.h"
#include "core/mesh/measures.h"
#include "core/ops/registry.h"
#include "core/samples/samples.h"
#include "test_util.h"

using namespace polylab;

namespace {

bool same_mesh(const HalfedgeMesh& a, const HalfedgeMesh& b) {
  const PolygonSoup sa = to_soup(a), sb = to_soup(b);
  return sa.positions == sb.positions && sa.face_offsets == sb.face_offsets &&
         sa.face_vertices == sb.face_vertices;
}

}  // namespace

TEST(Registry, HasTheCatalogueMeshOperations) {
  for (const char* name :
       {"mesh.triangulate", "mesh.normals", "mesh.clean", "mesh.largest_component",
        "mesh.flip_orientation", "mesh.normalize", "mesh.fill_holes"}) {
    const Operation* op = registry().find(name);
    ASSERT_NE(op, nullptr) << name;
    EXPECT_FALSE(op->description.empty());
    EXPECT_EQ(op->topic(), "mesh");
  }
  const Operation& fill = registry().get("mesh.fill_holes");
  ASSERT_FALSE(fill.params.empty());
  EXPECT_EQ(fill.params[0].name, "max_hole_edges");
  EXPECT_EQ(registry().get("mesh.clean").params[0].name, "merge_distance_ratio");
  EXPECT_EQ(registry().get("mesh.normals").params[0].name, "weighting");
  std::set<std::string> names;
  for (const Operation& op : registry().all()) EXPECT_TRUE(names.insert(op.name).second) << op.name;
  const auto json = operations_json();
  EXPECT_EQ(json.size(), registry().all().size());
  EXPECT_EQ(json[0]["name"], registry().all()[0].name);
}

TEST(Registry, UnknownOperationSuggestsNeighbours) {
  const std::string e = error_of([] { registry().get("mesh.fill_hole"); });
  EXPECT_NE(e.find("unknown operation 'mesh.fill_hole'"), std::string::npos) << e;
  EXPECT_NE(e.find("mesh.fill_holes"), std::string::npos) << e;
}

TEST(Params, TextAndJsonAreValidatedAgainstTheSchema) {
  const std::vector<ParamSpec> specs = {
      ParamSpec::integer("iterations", 10, 1, 1000, "how many"),
      ParamSpec::number("lambda", 0.5, 0.0, 1.0, "step"),
      ParamSpec::boolean("fix_boundary", false, "keep the boundary"),
      ParamSpec::choice("weights", {"uniform", "cotangent"}, "cotangent", "weights"),
  };
  ParamParser parser("smooth.test", specs);
  ParamValues v = parser.from_text({{"iterations", "25"}, {"fix_boundary", "yes"}});
  EXPECT_EQ(v.integer("iterations"), 25);
  EXPECT_EQ(v.number("lambda"), 0.5);
  EXPECT_TRUE(v.boolean("fix_boundary"));
  EXPECT_EQ(v.text("weights"), "cotangent");
  EXPECT_TRUE(v.is_set("iterations"));
  EXPECT_FALSE(v.is_set("lambda"));
  ParamValues j = parser.from_json(
      nlohmann::json::parse(R"({"lambda": 0.25, "weights": "uniform", "iterations": 3.0})"));
  EXPECT_EQ(j.number("lambda"), 0.25);
  EXPECT_EQ(j.integer("iterations"), 3);
  EXPECT_EQ(j.to_json()["weights"], "uniform");

  EXPECT_EQ(error_of([&] {
              parser.from_text({{"iterations", "0"}});
            }),
            "smooth.test: parameter 'iterations' must be between 1 and 1000 (got 0)");
  EXPECT_EQ(error_of([&] {
              parser.from_text({{"iters", "5"}});
            }),
            "smooth.test: unknown parameter 'iters'; its parameters are iterations, lambda, "
            "fix_boundary, weights");
  EXPECT_NE(error_of([&] {
              parser.from_text({{"lambda", "half"}});
            }).find("must be a number"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              parser.from_text({{"lambda", "nan"}});
            }).find("must be a number"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              parser.from_text({{"fix_boundary", "maybe"}});
            }).find("true or false"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              parser.from_text({{"weights", "cotan"}});
            }).find("one of uniform, cotangent"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              parser.from_json(nlohmann::json::parse(R"({"iterations": 2.5})"));
            }).find("whole number"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              parser.from_json(nlohmann::json::parse(R"({"lambda": "0.5"})"));
            }).find("must be a number"),
            std::string::npos);
  EXPECT_NE(error_of([&] { parser.from_json(nlohmann::json::parse("[1]")); }).find("object"),
            std::string::npos);

  // Text goes into JSON reports: malformed UTF-8 (a stray continuation byte, an overlong form,
  // a surrogate, a sequence cut short) is refused, well-formed text of every length accepted.
  const std::vector<ParamSpec> model_spec = {ParamSpec::model("target", "the model to align to")};
  ParamParser named("register.test", model_spec);
  for (const char* bad : {"orr\x97"
                          "al",
                          "\xC0\xAF", "\xED\xA0\x80", "scan\xE2\x82", "\xF4\x90\x80\x80"})
    EXPECT_EQ(error_of([&] {
                named.from_text({{"target", bad}});
              }),
              "register.test: parameter 'target' is not valid UTF-8 text")
        << bad;
  for (const char* good :
       {"scan.ply", "b\xC3\xA6rentzen.ply", "\xE2\x82\xAC", "\xF0\x9F\x90\xB0.obj"})
    EXPECT_EQ(named.from_text({{"target", good}}).text("target"), good);
}

TEST(RunOperation, FailureOrCancelLeavesTheModelIdentical) {
  Model model{make_icosphere(1.0, 2), {}};
  const HalfedgeMesh original = model.mesh;
  // An operation that changes the mesh, then fails halfway.
  Operation broken{"test.broken",
                   "changes the mesh then throws",
                   "a test",
                   Effect::Rebuilds,
                   InputKind::Mesh,
                   {},
                   [](Model& m, const ParamValues&, OpContext&) {
                     for (Vec3& p : m.mesh.positions()) p *= 2;
                     m.mesh.delete_face(FaceId(0));
                     throw InputError("something went wrong halfway");
                   }};
  Progress progress;
  EXPECT_EQ(
      error_of([&] { run_operation(model, broken, broken.parse(nlohmann::json()), progress); }),
      "something went wrong halfway");
  EXPECT_TRUE(same_mesh(model.mesh, original));
  EXPECT_MESH_VALID(model.mesh);

  // A cancel requested while it runs.
  Operation slow{"test.slow",
                 "steps through a long loop",
                 "a test",
                 Effect::Reshapes,
                 InputKind::Any,
                 {},
                 [](Model& m, const ParamValues&, OpContext& ctx) {
                   for (int i = 0; i < 1000; ++i) {
                     m.mesh.position(VertexId(0)).x() += 1;
                     if (i == 500) ctx.progress.cancel();
                     ctx.progress.step(i / 1000.0, "looping");
                   }
                 }};
  EXPECT_THROW(run_operation(model, slow, slow.parse(nlohmann::json()), progress), Cancelled);
  EXPECT_TRUE(same_mesh(model.mesh, original));
}

TEST(RunOperation, ChecksTheInputKindAndSummarizesFields) {
  Model cloud{make_sample("points-sphere"), {}};
  const Operation& fill = registry().get("mesh.fill_holes");
  Progress progress;
  EXPECT_EQ(error_of([&] { run_operation(cloud, fill, fill.parse(nlohmann::json()), progress); }),
            "mesh.fill_holes needs a mesh with faces; this model is a point cloud");

  Model model{make_grid(4, 4), {}};
  Operation field{"test.field",
                  "writes a vertex field",
                  "a test",
                  Effect::Measures,
                  InputKind::Mesh,
                  {},
                  [](Model& m, const ParamValues&, OpContext& ctx) {
                    auto f = m.mesh.add_vertex_property<double>("v:height");
                    for (VertexId v : m.mesh.vertices()) f[v] = double(v.idx());
                    ctx.add_field("height", FieldLocation::Vertex);
                  }};
  const OpResult r = run_operation(model, field, field.parse(nlohmann::json()), progress);
  ASSERT_EQ(r.fields.size(), 1u);
  EXPECT_EQ(r.figures["height"]["min"], 0.0);
  EXPECT_EQ(r.figures["height"]["max"], 24.0);
  EXPECT_EQ(r.figures["height"]["median"], 12.0);
  EXPECT_EQ(r.figures["height"]["mean"], 12.0);
  EXPECT_TRUE(model.mesh.has_vertex_property("v:height"));
}

TEST(RunOperation, ProgressReportsEveryStageHoweverShort) {
  // Within one reporting interval, steps of the same stage are dropped but a new stage is not.
  std::vector<std::string> seen;
  Progress progress([&](double, const std::string& stage) { seen.push_back(stage); }, nullptr,
                    std::chrono::milliseconds(60000));
  const std::string dynamic = "solving depth 3 of 8";
  for (const char* stage : {"neighbours", "neighbours", "octree", "octree", dynamic.c_str()})
    progress.step(0.1, stage);
  EXPECT_EQ(seen, (std::vector<std::string>{"neighbours", "octree", "solving depth 3 of 8"}));
}

TEST(RunOperation, ProgressRisesMonotonicallyToOne) {
  Model model{make_icosphere(1.0, 3), {}};
  // Cut a large hole so filling takes many steps.
  for (FaceId f : model.mesh.faces())
    if (face_centroid(model.mesh, f).z() > 0.5) model.mesh.delete_face(f);
  model.mesh.garbage_collection();
  std::vector<double> seen;
  Progress progress([&](double f, const std::string&) { seen.push_back(f); }, nullptr,
                    std::chrono::milliseconds(0));
  const Operation& fill = registry().get("mesh.fill_holes");
  run_operation(model, fill, fill.parse(nlohmann::json()), progress);
  ASSERT_GT(seen.size(), 10u);
  for (size_t i = 1; i < seen.size(); ++i) {
    EXPECT_GE(seen[i], seen[i - 1]);
  }
  EXPECT_EQ(seen.back(), 1.0);
}

namespace {

// The model an operation is tried on across the registry: a sphere, a cloud, a control net
// for spline.surface, a disc for spline.fit (which flattens it).
Model input_for(const Operation& op) {
  if (op.input == InputKind::PointCloud) return {make_sample("points-sphere"), {}};
  if (op.name == "spline.surface") return {make_sample("control-net"), {}};
  if (op.name == "spline.fit") return {make_grid(8, 8, 1.0, 1.0, false), {}};
  return {make_icosphere(1.0, 3), {}};
}

}  // namespace

TEST(RunOperation, EveryOperationGivesASoundVisibleResultWithItsDefaults) {
  // Each operation, with its defaults on a model it is meant for, returns a sound result (valid
  // mesh, finite positions, normals and figures: test_util.h), keeps what its effect promises,
  // and shows something: figures, fields, or a changed model. Awkward inputs are in
  // awkward_meshes_test.cpp.
  const Model sphere{make_icosphere(1.0, 3), {}};
  const ModelResolver resolver = [&](const std::string&) -> const Model& { return sphere; };
  for (const Operation& op : registry().all()) {
    SCOPED_TRACE(op.name);
    Model model = input_for(op);
    const Model before = model;
    nlohmann::json params = nlohmann::json::object();
    for (const ParamSpec& p : op.params)
      if (p.type == ParamType::Model) params[p.name] = "original";
    Progress progress;
    if (op.name == "register.pairs") {  // its default (no pairs) asks the user for some
      EXPECT_THROW(run_operation(model, op, op.parse(params), progress, &resolver), InputError);
      continue;
    }
    const OpResult r = run_operation(model, op, op.parse(params), progress, &resolver);
    EXPECT_EQ(result_problem(model.mesh, r), "");
    const bool same_elements = model.mesh.n_vertices() == before.mesh.n_vertices() &&
                               model.mesh.n_faces() == before.mesh.n_faces();
    if (op.effect != Effect::Rebuilds) {
      EXPECT_TRUE(same_elements);
    }
    if (op.effect == Effect::Measures) {
      EXPECT_EQ(model.mesh.positions(), before.mesh.positions());
    }
    const PolygonSoup after_soup = to_soup(model.mesh), before_soup = to_soup(before.mesh);
    const bool changed = !same_elements || after_soup.positions != before_soup.positions ||
                         after_soup.face_vertices != before_soup.face_vertices ||
                         after_soup.normals != before_soup.normals;
    EXPECT_TRUE(changed || !r.fields.empty() || r.figures.size() > 0) << "nothing to show";
  }
}

TEST(RunOperation, TransformAppliesAMatrixAndKeepsFacesOutward) {
  Progress progress;
  const Operation& op = registry().get("mesh.transform");
  Model cube{make_icosphere(1.0, 2), {}};
  run_operation(cube, op, op.parse(nlohmann::json{{"matrix", "0 -1 0 1, 1 0 0 2, 0 0 1 3"}}),
                progress);
  EXPECT_NEAR(bounding_box(cube.mesh).center().x(), 1.0, 1e-12);
  run_operation(cube, op, op.parse(nlohmann::json{{"matrix", "-2 0 0 0 0 2 0 0 0 0 2 0 0 0 0 1"}}),
                progress);
  EXPECT_GT(enclosed_volume(cube.mesh), 0) << "a mirror turns the faces too";
  EXPECT_NE(error_of([&] {
              run_operation(cube, op, op.parse(nlohmann::json{{"matrix", "1 2 3"}}), progress);
            }).find("12 or 16"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              run_operation(cube, op,
                            op.parse(nlohmann::json{{"matrix", "0 0 0 0 0 0 0 0 0 0 0 0"}}),
                            progress);
            }).find("singular"),
            std::string::npos);
}

namespace {

// Runs `name` with text parameters on the model (other models resolve to `other`).
OpResult run(Model& model, const std::string& name,
             const std::vector<std::pair<std::string, std::string>>& params = {},
             const Model* other = nullptr) {
  const Operation& op = registry().get(name);
  const ModelResolver resolver = [&](const std::string&) -> const Model& { return *other; };
  Progress progress;
  return run_operation(model, op, op.parse(params), progress, other ? &resolver : nullptr);
}

std::set<std::string> fields_of(const HalfedgeMesh& mesh) {
  const std::vector<std::string> names = field_names(mesh);
  return {names.begin(), names.end()};
}

}  // namespace

TEST(FieldsFollowGeometry, AnOperationThatRebuildsDropsTheFieldsItDoesNotWrite) {
  Model model{make_icosphere(1.0, 3), {}};
  run(model, "curvature.principal");
  run(model, "curvature.mean");
  EXPECT_EQ(fields_of(model.mesh).count("mean_curvature"), 1u);
  EXPECT_EQ(fields_of(model.mesh).count("principal_direction_max"), 1u);
  const OpResult r = run(model, "remesh.isotropic", {{"iterations", "2"}});
  EXPECT_TRUE(fields_of(model.mesh).empty());
  const std::set<std::string> dropped(r.dropped_fields.begin(), r.dropped_fields.end());
  EXPECT_EQ(dropped.count("mean_curvature"), 1u);
  EXPECT_EQ(dropped.count("principal_direction_min"), 1u);
  // Its own fields stay: a rebuild that writes a field keeps that one.
  Model cloud{make_sample("points-sphere"), {}};
  cloud.mesh.add_vertex_property<double>("v:stale");
  const OpResult k = run(cloud, "points.remove_outliers");
  EXPECT_EQ(k.dropped_fields, std::vector<std::string>{"stale"});
  EXPECT_FALSE(cloud.mesh.has_vertex_property("v:stale"));
}

TEST(FieldsFollowGeometry, SmoothingDropsCurvatureButKeepsItsSelection) {
  Model model{make_sample("noisy-sphere"), {}};
  run(model, "curvature.mean");
  auto selection = model.mesh.add_vertex_property<double>("v:upper");
  for (VertexId v : model.mesh.vertices()) selection[v] = model.mesh.position(v).z() > 0 ? 1 : 0;
  const OpResult r = run(model, "smooth.taubin", {{"selection", "upper"}});
  EXPECT_EQ(r.dropped_fields, std::vector<std::string>{"mean_curvature"});
  EXPECT_EQ(fields_of(model.mesh), std::set<std::string>{"upper"});
  // Without a selection parameter naming it, the field is dropped too.
  const OpResult again = run(model, "smooth.laplacian");
  EXPECT_EQ(again.dropped_fields, std::vector<std::string>{"upper"});
}

TEST(FieldsFollowGeometry, EveryOperationIsWhatItDeclares) {
  // Measures: positions and connectivity untouched, every field kept. Reshapes: the same
  // faces on the same vertices. Checked over the whole registry, so a wrong declaration fails.
  const Model sphere{make_icosphere(1.0, 3), {}};
  for (const Operation& op : registry().all()) {
    if (op.effect == Effect::Rebuilds || op.name == "register.pairs") continue;
    Model model = input_for(op);
    model.mesh.add_vertex_property<double>("v:marker", 1.0);
    const PolygonSoup before = to_soup(model.mesh);
    std::vector<std::pair<std::string, std::string>> params;
    for (const ParamSpec& p : op.params)
      if (p.type == ParamType::Model) params.emplace_back(p.name, "other");
    Model other = sphere;
    for (Vec3& p : other.mesh.positions()) p = 1.1 * p + Vec3(0.05, 0, 0);
    run(model, op.name, params, &other);
    const PolygonSoup after = to_soup(model.mesh);
    EXPECT_EQ(after.face_offsets, before.face_offsets) << op.name;
    // The same vertices around each face (a flip reverses their order).
    for (size_t f = 0; f + 1 < std::min(before.face_offsets.size(), after.face_offsets.size());
         ++f) {
      auto corners = [f](const PolygonSoup& soup) {
        std::vector<uint32_t> v(soup.face_vertices.begin() + soup.face_offsets[f],
                                soup.face_vertices.begin() + soup.face_offsets[f + 1]);
        std::sort(v.begin(), v.end());
        return v;
      };
      ASSERT_EQ(corners(after), corners(before)) << op.name << ", face " << f;
    }
    EXPECT_EQ(after.positions.size(), before.positions.size()) << op.name;
    if (op.effect == Effect::Measures) {
      EXPECT_EQ(after.positions, before.positions) << op.name;
      EXPECT_TRUE(model.mesh.has_vertex_property("v:marker")) << op.name;
    } else {
      EXPECT_FALSE(model.mesh.has_vertex_property("v:marker")) << op.name;
    }
  }
}
