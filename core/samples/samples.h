// Shapes generated in code, and the built-in samples that the CLI (`sample:NAME`), the tests
// and the web sample menu share.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "core/mesh/halfedge_mesh.h"

namespace polylab {

/// Icosahedron subdivided `subdivisions` times, projected to the sphere: 10 * 4^s + 2 vertices,
/// nearly uniform triangles. Outward-facing.
HalfedgeMesh make_icosphere(double radius = 1.0, int subdivisions = 4);

/// Torus around the z axis with tube radius r, triangulated from a (major x minor) grid, or
/// left as quads.
HalfedgeMesh make_torus(double major_radius = 1.0, double minor_radius = 0.4,
                        int major_segments = 96, int minor_segments = 48, bool quads = false);

/// Axis-aligned cube [-s/2, s/2]^3 with each face a (n x n) grid: sharp edges, flat faces.
HalfedgeMesh make_cube(double size = 2.0, int segments = 16, bool quads = false);

/// Open cylinder (a tube without caps) of the given radius around the z axis, z in
/// [0, height], with `segments` around and `rings` along; two boundary loops.
HalfedgeMesh make_cylinder(double radius = 1.0, double height = 2.0, int segments = 64,
                           int rings = 32, bool quads = false);

/// Planar grid in z = 0 over [0, width] x [0, height] with (nx x ny) cells; an open disc.
HalfedgeMesh make_grid(int nx, int ny, double width = 1.0, double height = 1.0, bool quads = false);

/// The Stanford bunny of the npm package `bunny` (1,839 vertices, 3,674 triangles).
HalfedgeMesh make_bunny();

struct NoiseParams {
  double sigma = 0.01;       // standard deviation of the displacement, model units
  bool along_normal = true;  // displace along the vertex normal, or isotropically
  uint64_t seed = 1;
};
/// Adds Gaussian noise to every vertex position.
void add_noise(HalfedgeMesh& mesh, const NoiseParams& params);

struct SurfaceSampleParams {
  size_t count = 10000;
  bool with_normals = true;  // store the face normal of each sample in v:normal
  uint64_t seed = 1;
};
/// Points uniformly distributed over the surface (area-weighted face choice, uniform
/// barycentric coordinates). Returns a point cloud: a mesh with vertices and no faces.
HalfedgeMesh sample_surface(const HalfedgeMesh& mesh, const SurfaceSampleParams& params);

struct SampleInfo {
  std::string name;         // e.g. "noisy-sphere"
  std::string description;  // one line for menus
  bool point_cloud = false;
};
/// Every built-in sample, in menu order.
const std::vector<SampleInfo>& list_samples();

/// The samples as JSON for the web menu: [{name, description, pointCloud}].
nlohmann::ordered_json samples_json();

/// Makes a built-in sample by name; throws InputError naming the known samples otherwise.
HalfedgeMesh make_sample(const std::string& name);

}  // namespace polylab
