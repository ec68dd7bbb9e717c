#include "core/mesh/stats.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/io/number_format.h"

#include "core/mesh/topology.h"

namespace polylab {

namespace {

// A figure past the double range would reach JSON as null and the panel as "NaN": such a model
// is refused by name, with what to do about it, instead (the hardening issue's awkward inputs).
void check_figures_finite(const MeshStats& s) {
  const std::pair<const char*, double> figures[] = {
      {"bounding-box diagonal", s.bbox.is_empty() ? 0.0 : s.bbox.diagonal()},
      {"area", s.area},
      {"volume", s.volume},
      {"largest edge length", s.edge_lengths.max},
      {"mean edge length", s.edge_lengths.mean},
      {"edge-length deviation", s.edge_lengths.stddev}};
  for (const auto& [name, value] : figures) {
    if (std::isfinite(value)) continue;
    const double largest = s.bbox.is_empty() ? 0.0
                                             : std::max(s.bbox.min.cwiseAbs().maxCoeff(),
                                                        s.bbox.max.cwiseAbs().maxCoeff());
    throw InputError(
        std::string("the model's ") + name + " overflows double precision (its coordinates reach " +
        number_string(largest) + "); scale it down with mesh.normalize before measuring it");
  }
}

}  // namespace

MeshStats compute_stats(const HalfedgeMesh& mesh, const BuildReport& repairs) {
  MeshStats s;
  s.vertices = mesh.n_vertices();
  s.edges = mesh.n_edges();
  s.faces = mesh.n_faces();
  s.point_cloud = s.faces == 0;
  const Components c = connected_components(mesh);
  s.components = c.count;
  s.isolated_vertices = c.isolated_vertices;
  for (const auto& info : c.info) {
    s.boundary_loops += info.boundary_loops;
    s.genus += info.genus();
  }
  s.euler_characteristic = euler_characteristic(mesh);
  s.repairs = repairs;
  s.manifold = repairs.manifold();
  s.triangle_mesh = s.faces > 0;
  for (FaceId f : mesh.faces()) {
    const size_t k = mesh.valence(f);
    s.max_face_degree = std::max(s.max_face_degree, k);
    if (k != 3) s.triangle_mesh = false;
  }
  s.bbox = bounding_box(mesh);
  s.area = surface_area(mesh);
  s.volume = enclosed_volume(mesh);
  s.edge_lengths = edge_length_stats(mesh);
  s.has_normals = mesh.has_vertex_property("v:normal");
  s.has_colors = mesh.has_vertex_property("v:color");
  s.has_texcoords =
      mesh.has_halfedge_property("h:texcoord") || mesh.has_vertex_property("v:texcoord");
  for (const std::string& name : mesh.vertex_property_names())
    if (name.rfind("v:", 0) == 0 && mesh.get_vertex_property<double>(name))
      s.fields.emplace_back(name.substr(2), false);
  for (const std::string& name : mesh.face_property_names())
    if (name.rfind("f:", 0) == 0 && mesh.get_face_property<double>(name))
      s.fields.emplace_back(name.substr(2), true);
  for (const std::string& name : mesh.vertex_property_names())
    if (name.rfind("v:", 0) == 0 && name != "v:point" && name != "v:normal" &&
        mesh.get_vertex_property<Vec3>(name))
      s.vector_fields.push_back(name.substr(2));
  check_figures_finite(s);
  return s;
}

std::string stats_to_json(const MeshStats& s, int indent) {
  using nlohmann::json;
  auto vec = [](const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); };
  json j;
  j["vertices"] = s.vertices;
  j["edges"] = s.edges;
  j["faces"] = s.faces;
  j["components"] = s.components;
  j["boundary_loops"] = s.boundary_loops;
  j["genus"] = s.genus;
  j["euler_characteristic"] = s.euler_characteristic;
  j["manifold"] = s.manifold;
  j["point_cloud"] = s.point_cloud;
  j["triangle_mesh"] = s.triangle_mesh;
  j["max_face_degree"] = s.max_face_degree;
  j["isolated_vertices"] = s.isolated_vertices;
  if (s.bbox.is_empty()) {
    j["bbox"] = {{"min", json::array()}, {"max", json::array()}, {"diagonal", 0.0}};
  } else {
    j["bbox"] = {
        {"min", vec(s.bbox.min)}, {"max", vec(s.bbox.max)}, {"diagonal", s.bbox.diagonal()}};
  }
  j["area"] = s.area;
  if (s.faces > 0 && s.boundary_loops == 0) j["volume"] = s.volume;
  j["edge_length"] = {{"min", s.edge_lengths.min},
                      {"max", s.edge_lengths.max},
                      {"mean", s.edge_lengths.mean},
                      {"stddev", s.edge_lengths.stddev}};
  j["attributes"] = {
      {"normals", s.has_normals}, {"colors", s.has_colors}, {"texcoords", s.has_texcoords}};
  j["fields"] = json::array();
  for (const auto& [name, per_face] : s.fields)
    j["fields"].push_back({{"name", name}, {"location", per_face ? "face" : "vertex"}});
  j["vector_fields"] = s.vector_fields;
  j["repairs"] = {{"non_manifold_edges", s.repairs.non_manifold_edges},
                  {"inconsistent_edges", s.repairs.inconsistent_edges},
                  {"non_manifold_vertices", s.repairs.non_manifold_vertices},
                  {"added_vertices", s.repairs.added_vertices},
                  {"degenerate_faces", s.repairs.degenerate_faces}};
  j["warnings"] = s.repairs.warnings;
  return j.dump(indent);
}

std::string stats_to_text(const MeshStats& s) {
  char line[256];
  std::string out;
  auto add = [&](const char* label, const std::string& value) {
    std::snprintf(line, sizeof(line), "  %-16s %s\n", label, value.c_str());
    out += line;
  };
  auto num = [](double v) {
    char b[64];
    std::snprintf(b, sizeof(b), "%.6g", v);
    return std::string(b);
  };
  auto vec = [&](const Eigen::Vector3d& v) {
    return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]";
  };
  add("vertices", std::to_string(s.vertices));
  if (s.point_cloud) {
    add("kind", "point cloud");
  } else {
    add("edges", std::to_string(s.edges));
    std::string kind = s.triangle_mesh
                           ? "triangles"
                           : "polygons, up to " + std::to_string(s.max_face_degree) + " sides";
    add("faces", std::to_string(s.faces) + " (" + kind + ")");
    add("components", std::to_string(s.components));
    add("boundary loops", std::to_string(s.boundary_loops));
    add("genus", std::to_string(s.genus));
    add("euler char.", std::to_string(s.euler_characteristic));
    std::string m = s.manifold ? "yes" : "no";
    if (!s.manifold) {
      m += " (repaired on load: " + std::to_string(s.repairs.non_manifold_edges) +
           " non-manifold edges, " + std::to_string(s.repairs.inconsistent_edges) +
           " inconsistent edges, " + std::to_string(s.repairs.non_manifold_vertices) +
           " non-manifold vertices)";
    }
    add("manifold", m);
    if (s.repairs.degenerate_faces)
      add("dropped", std::to_string(s.repairs.degenerate_faces) + " degenerate faces");
  }
  if (!s.bbox.is_empty())
    add("bounding box",
        vec(s.bbox.min) + " .. " + vec(s.bbox.max) + ", diagonal " + num(s.bbox.diagonal()));
  for (const std::string& w : s.repairs.warnings) add("warning", w);
  if (!s.point_cloud) {
    add("area", num(s.area));
    if (s.boundary_loops == 0) add("volume", num(s.volume));
    add("edge length", "min " + num(s.edge_lengths.min) + ", mean " + num(s.edge_lengths.mean) +
                           ", max " + num(s.edge_lengths.max));
  }
  return out;
}

}  // namespace polylab
