// Helpers shared by the native tests.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"
#include "core/mesh/measures.h"
#include "core/mesh/validity.h"
#include "core/ops/registry.h"
#include "core/samples/samples.h"

#define EXPECT_MESH_VALID(mesh)                                     \
  do {                                                              \
    const auto validity_report = polylab::check_validity(mesh);     \
    EXPECT_TRUE(validity_report.ok()) << validity_report.summary(); \
  } while (0)

/// A progress that nobody watches, for the calls that take one.
inline polylab::Progress quiet;

/// The bunny (a real scan) as scans come: two holes cut in it, and noise of a tenth of its mean
/// edge along the normals.
inline polylab::HalfedgeMesh rough_open_bunny() {
  polylab::HalfedgeMesh mesh = polylab::make_bunny();
  const double edge = polylab::edge_length_stats(mesh).mean;
  for (const polylab::VertexId centre : {polylab::VertexId(100), polylab::VertexId(1200)}) {
    const polylab::Vec3 c = mesh.position(centre);
    for (polylab::FaceId f : mesh.faces())
      if ((polylab::face_centroid(mesh, f) - c).norm() < 4 * edge) mesh.delete_face(f);
  }
  mesh.garbage_collection();
  polylab::NoiseParams noise;
  noise.sigma = 0.1 * edge;
  polylab::add_noise(mesh, noise);
  return mesh;
}

/// A point cloud with a normal per point.
struct Cloud {
  std::vector<polylab::Vec3> points, normals;
};

/// Runs a registered operation with parameters as text, quietly.
inline polylab::OpResult run_op(
    polylab::Model& m, const std::string& name,
    const std::vector<std::pair<std::string, std::string>>& params = {}) {
  const polylab::Operation& o = polylab::registry().get(name);
  return polylab::run_operation(m, o, o.parse(params), quiet);
}

/// The message of the polylab::Error that f throws, or "(no error)".
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const polylab::Error& e) {
    return e.what();
  }
  return "(no error)";
}

/// The first figure that is null or not a finite number, or "" (a non-finite double becomes
/// null when the figures are written as JSON).
inline std::string figure_problem(const nlohmann::ordered_json& j, const std::string& path) {
  if (j.is_null()) return path + " is null";
  if (j.is_number_float() && !std::isfinite(j.get<double>()))
    return path + " is " + std::to_string(j.get<double>());
  if (j.is_object())
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string p = figure_problem(it.value(), path + "." + it.key());
      if (!p.empty()) return p;
    }
  if (j.is_array())
    for (size_t i = 0; i < j.size(); ++i) {
      const std::string p = figure_problem(j[i], path + "[" + std::to_string(i) + "]");
      if (!p.empty()) return p;
    }
  return "";
}

/// What is wrong with an operation's result, or "" when it is sound: a valid mesh whose positions,
/// normals and figures are finite, and whose fields hold finite numbers or NaN ("no value").
inline std::string result_problem(const polylab::HalfedgeMesh& mesh,
                                  const polylab::OpResult& result) {
  const polylab::ValidityReport validity = polylab::check_validity(mesh);
  if (!validity.ok()) return "invalid mesh: " + validity.summary();
  for (polylab::VertexId v : mesh.vertices())
    if (!mesh.position(v).allFinite())
      return "vertex " + std::to_string(v.idx()) + " is not finite";
  if (auto normals = mesh.get_vertex_property<polylab::Vec3>("v:normal"))
    for (polylab::VertexId v : mesh.vertices())
      if (!normals[v].allFinite()) return "the normal of vertex " + std::to_string(v.idx());
  for (const polylab::FieldInfo& field : result.fields) {
    if (field.location == polylab::FieldLocation::Vertex) {
      if (auto p = mesh.get_vertex_property<double>("v:" + field.name))
        for (polylab::VertexId v : mesh.vertices())
          if (std::isinf(p[v]))
            return "field " + field.name + " at vertex " + std::to_string(v.idx()) + " is " +
                   std::to_string(p[v]);
    } else if (auto p = mesh.get_face_property<double>("f:" + field.name)) {
      for (polylab::FaceId f : mesh.faces())
        if (std::isinf(p[f]))
          return "field " + field.name + " at face " + std::to_string(f.idx()) + " is " +
                 std::to_string(p[f]);
    }
  }
  return figure_problem(result.figures, "figures");
}
