#include "core/ops/op_support.h"

#include <cmath>
#include <sstream>

#include "core/mesh/measures.h"
#include "core/mesh/topology.h"
#include "core/mesh/triangulate.h"
#include "core/pointcloud/normals.h"
#include "core/pointcloud/point_cloud.h"

namespace polylab {

const HalfedgeMesh& triangles_of(const HalfedgeMesh& mesh, HalfedgeMesh& storage,
                                 Progress& progress) {
  if (mesh.is_triangle_mesh()) return mesh;
  storage = mesh;
  triangulate(storage, progress);
  return storage;
}

std::vector<uint8_t> selection_from_field(const HalfedgeMesh& mesh, const std::string& name) {
  if (name.empty()) return {};
  std::vector<uint8_t> mask(mesh.vertices_size(), 0);
  if (auto p = mesh.get_vertex_property<double>("v:" + name)) {
    for (VertexId v : mesh.vertices()) mask[v.idx()] = p[v] > 0.5;
    return mask;
  }
  if (auto p = mesh.get_face_property<double>("f:" + name)) {
    for (FaceId f : mesh.faces())
      if (p[f] > 0.5)
        for (VertexId v : mesh.vertices(f)) mask[v.idx()] = 1;
    return mask;
  }
  std::string fields;
  for (const std::string& n : mesh.vertex_property_names())
    if (n.rfind("v:", 0) == 0 && mesh.get_vertex_property<double>(n))
      fields += (fields.empty() ? "" : ", ") + n.substr(2);
  for (const std::string& n : mesh.face_property_names())
    if (n.rfind("f:", 0) == 0 && mesh.get_face_property<double>(n))
      fields += (fields.empty() ? "" : ", ") + n.substr(2);
  throw InputError(
      "there is no field '" + name + "' to select vertices with" +
      (fields.empty() ? std::string("; the model has no fields") : "; the fields are " + fields));
}

void store_vertex_field(Model& model, OpContext& ctx, const std::string& name,
                        const std::vector<double>& values) {
  auto p = model.mesh.vertex_property<double>("v:" + name, 0.0);
  p.vector() = values;
  p.vector().resize(model.mesh.vertices_size(), std::nan(""));
  ctx.add_field(name, FieldLocation::Vertex);
}

void store_face_field(Model& model, OpContext& ctx, const std::string& name,
                      const std::vector<double>& values) {
  auto p = model.mesh.face_property<double>("f:" + name, 0.0);
  p.vector() = values;
  p.vector().resize(model.mesh.faces_size(), std::nan(""));
  ctx.add_field(name, FieldLocation::Face);
}

void model_points(const HalfedgeMesh& mesh, size_t min_points, bool estimate, Progress& progress,
                  const std::string& what, std::vector<Vec3>& points, std::vector<Vec3>& normals,
                  bool* estimated, int normals_k) {
  points = checked_points(mesh, min_points, what.c_str());
  if (estimated) *estimated = false;
  std::vector<Vec3> all;
  if (auto stored = mesh.get_vertex_property<Vec3>("v:normal")) {
    all = stored.vector();
  } else if (mesh.n_faces() > 0) {
    all = vertex_normals(mesh);
  } else if (estimate) {
    NormalParams params;
    params.k = normals_k;
    all = estimate_normals(mesh, params, progress);
    if (estimated) *estimated = true;
  }
  normals.clear();
  if (all.empty()) return;
  for (VertexId v : mesh.vertices())
    if (!mesh.is_deleted(v)) normals.push_back(all[v.idx()].normalized());
}

bool parse_numbers(const std::string& text, std::vector<double>& out) {
  std::string clean = text;
  for (char& c : clean)
    if (c == ',') c = ' ';
  std::stringstream in(clean);
  out.clear();
  for (double x; in >> x;) {
    if (!std::isfinite(x)) return false;
    out.push_back(x);
  }
  return in.eof();
}

void report_displacement(const HalfedgeMesh& before, const HalfedgeMesh& after, OpContext& ctx) {
  const double diagonal = bounding_box(before).diagonal();
  double max = 0, sum_sq = 0;
  size_t n = 0;
  for (VertexId v : after.vertices()) {
    const double d = (after.position(v) - before.position(v)).norm();
    max = std::max(max, d);
    sum_sq += d * d;
    ++n;
  }
  if (diagonal > 0 && n > 0) {
    ctx.figures["max_displacement_ratio"] = max / diagonal;
    ctx.figures["rms_displacement_ratio"] = std::sqrt(sum_sq / double(n)) / diagonal;
  }
  if (after.n_faces() > 0 && boundary_loops(after).empty()) {
    const double v0 = enclosed_volume(before), v1 = enclosed_volume(after);
    if (v0 != 0) ctx.figures["volume_change"] = (v1 - v0) / std::abs(v0);
  }
}

}  // namespace polylab
