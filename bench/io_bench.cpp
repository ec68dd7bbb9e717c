// File parsing and halfedge construction on a generated 1M-triangle mesh (issue 2's benchmark):
// binary PLY and OBJ from memory to a validated halfedge mesh.
#include <cstring>

#include "bench.h"
#include "core/io/formats.h"
#include "core/io/io.h"
#include "core/mesh/build.h"
#include "core/mesh/measures.h"
#include "core/mesh/stats.h"
#include "core/samples/samples.h"

namespace polylab::bench {

const HalfedgeMesh& bumpy_sphere();  // simplification_bench.cpp
const HalfedgeMesh& bunny_mesh();    // simplification_bench.cpp

namespace {

// A torus of 1000 x 500 quads split into 1,000,000 triangles (500,000 vertices).
const PolygonSoup& million_triangles() {
  static const PolygonSoup soup = to_soup(make_torus(1.0, 0.4, 1000, 500));
  return soup;
}

const std::vector<uint8_t>& ply_bytes() {
  static const std::vector<uint8_t> bytes = write_ply(million_triangles(), true);
  return bytes;
}

const std::vector<uint8_t>& obj_bytes() {
  static const std::vector<uint8_t> bytes = write_obj(million_triangles());
  return bytes;
}

double parse_and_build(const std::vector<uint8_t>& bytes, FileFormat format) {
  PolygonSoup soup = read_soup(bytes, format);
  BuildResult r = build_mesh(soup);
  return double(r.mesh.n_faces());
}

const Registrar ply({"io.read_ply_binary_1M", "triangles",
                     [] { return parse_and_build(ply_bytes(), FileFormat::Ply); }},
                    [] { ply_bytes(); });
const Registrar obj({"io.read_obj_1M", "triangles",
                     [] { return parse_and_build(obj_bytes(), FileFormat::Obj); }},
                    [] { obj_bytes(); });
const Registrar build({"mesh.build_halfedge_1M", "triangles",
                       [] { return double(build_mesh(million_triangles()).mesh.n_faces()); }},
                      [] { million_triangles(); });
const Registrar write({"io.write_ply_binary_1M", "triangles",
                       [] {
                         return double(write_ply(million_triangles(), true).size() > 0
                                           ? million_triangles().num_faces()
                                           : 0);
                       }},
                      [] { million_triangles(); });

}  // namespace

void write_raw_doubles(const std::string& path, const double* values, size_t count) {
  std::vector<uint8_t> bytes(count * sizeof(double));
  std::memcpy(bytes.data(), values, bytes.size());
  write_file_bytes(path, bytes);
}

int write_inputs(const std::string& folder) {
  write_file_bytes(folder + "/torus_1M.ply", ply_bytes());
  write_file_bytes(folder + "/torus_1M.obj", obj_bytes());
  write_file_bytes(folder + "/bumpy_1.3M.ply", write_ply(to_soup(bumpy_sphere()), true));
  write_file_bytes(folder + "/bunny.ply", write_ply(to_soup(bunny_mesh()), true));
  write_ball_points(folder + "/ball_1M.f64");
  write_square_points(folder + "/square_1M.f64");
  return 0;
}

}  // namespace polylab::bench

namespace polylab::bench {
namespace {
const HalfedgeMesh& million_mesh() {
  static const HalfedgeMesh mesh = build_mesh(million_triangles()).mesh;
  return mesh;
}
const Registrar stats({"mesh.stats_1M", "triangles",
                       [] { return double(compute_stats(million_mesh()).faces); }},
                      [] { million_mesh(); });
const Registrar normals({"mesh.vertex_normals_1M", "triangles",
                         [] { return double(vertex_normals(million_mesh()).size() * 2); }},
                        [] { million_mesh(); });
}  // namespace
}  // namespace polylab::bench
