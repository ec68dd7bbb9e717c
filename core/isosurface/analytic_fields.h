// Implicit test shapes for isosurface extraction, each negative inside, with the box it fills.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/geometry/bbox.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct AnalyticField {
  std::string name;
  std::function<double(const Vec3&)> value;
  BoundingBox box;            // where to sample it (the zero set lies inside)
  long euler_characteristic;  // of its zero set: 2 for a sphere, 0 for a torus, ...
};

/// sphere (radius 1), torus (R = 1, r = 0.4), two_spheres (radius 1, touching at the origin,
/// joined as the union: one closed surface of genus 0), gyroid (a gyroid cut by a ball of
/// radius 2.2, closed with high genus; its Euler characteristic depends on the cut: -1 here,
/// meaning unknown). InputError for another name.
const AnalyticField& analytic_field(const std::string& name);
std::vector<std::string> analytic_field_names();

}  // namespace polylab
