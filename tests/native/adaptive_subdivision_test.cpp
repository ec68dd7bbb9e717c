// Adaptive subdivision: a selection refines only its faces, with the red-green closure for the
// triangle schemes, transition polygons for Catmull-Clark and no closure at all for sqrt(3);
// the rest of the mesh keeps its vertices where they were.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/measures/quality.h"
#include "core/mesh/measures.h"
#include "core/mesh/topology.h"
#include "core/ops/registry.h"
#include "core/samples/samples.h"
#include "core/subdivision/butterfly.h"
#include "core/subdivision/catmull_clark.h"
#include "core/subdivision/doo_sabin.h"
#include "core/subdivision/loop.h"
#include "core/subdivision/midpoint.h"
#include "core/subdivision/sqrt3.h"
#include "test_util.h"

using namespace polylab;

namespace {

std::vector<uint8_t> select_above(const HalfedgeMesh& mesh, int axis, double threshold) {
  std::vector<uint8_t> selected(mesh.vertices_size(), 0);
  for (VertexId v : mesh.vertices()) selected[v.idx()] = mesh.position(v)[axis] > threshold;
  return selected;
}

SubdivisionParams adaptive(int levels, std::vector<uint8_t> selection) {
  SubdivisionParams p;
  p.levels = levels;
  p.selection = std::move(selection);
  return p;
}

size_t faces_selected(const HalfedgeMesh& mesh, const std::vector<uint8_t>& selection) {
  size_t n = 0;
  for (FaceId f : mesh.faces()) {
    bool all = true;
    for (VertexId v : mesh.vertices(f)) all = all && selection[v.idx()];
    n += all;
  }
  return n;
}

// Old vertices keep their indices level after level: those outside the selection must not move.
size_t moved_outside(const HalfedgeMesh& coarse, const HalfedgeMesh& fine,
                     const std::vector<uint8_t>& selection) {
  size_t moved = 0;
  for (VertexId v : coarse.vertices())
    if (!selection[v.idx()]) moved += fine.position(v) != coarse.position(v);
  return moved;
}

double smallest_angle(const HalfedgeMesh& mesh) {
  return mesh_quality(mesh).min_angle;
}

}  // namespace

TEST(AdaptiveSubdivision, LoopRefinesTheSelectionWithRedGreenClosure) {
  const HalfedgeMesh sphere = make_icosphere(1.0, 3);
  const std::vector<uint8_t> upper = select_above(sphere, 2, 0.0);
  const HalfedgeMesh fine = subdivide_loop(sphere, adaptive(3, upper), quiet);
  EXPECT_MESH_VALID(fine);
  EXPECT_TRUE(fine.is_triangle_mesh());
  EXPECT_EQ(genus(fine), 0);
  EXPECT_EQ(boundary_loops(fine).size(), 0u);
  EXPECT_EQ(moved_outside(sphere, fine, upper), 0u);
  // The lower half is untouched: its faces are the coarse ones, except the transition band.
  size_t below = 0, coarse_below = 0;
  for (FaceId f : fine.faces()) below += face_centroid(fine, f).z() < -0.2;
  for (FaceId f : sphere.faces()) coarse_below += face_centroid(sphere, f).z() < -0.2;
  EXPECT_EQ(below, coarse_below);
  // The upper half is refined three times over, all but a band along its rim.
  EXPECT_GT(fine.n_faces(), sphere.n_faces() + 40 * faces_selected(sphere, upper));
  // Transition triangles are cut once and never again: no angle falls far below the 30 degrees
  // a first cut of a near-equilateral triangle makes (cutting it again would halve them).
  EXPECT_GT(smallest_angle(fine), 0.4 * smallest_angle(sphere));
  // Deep inside, the scheme's own rules: the pole is where uniform Loop puts it.
  const HalfedgeMesh uniform = subdivide_loop(sphere, adaptive(3, {}), quiet);
  VertexId pole;
  for (VertexId v : sphere.vertices())
    if (!pole.is_valid() || sphere.position(v).z() > sphere.position(pole).z()) pole = v;
  EXPECT_LT((fine.position(pole) - uniform.position(pole)).norm(), 1e-15);
  EXPECT_GT((fine.position(pole) - sphere.position(pole)).norm(), 1e-4);
}

TEST(AdaptiveSubdivision, OnARealScanOnlyTheSelectedPartGrows) {
  // The bunny: uneven triangles, open at the bottom. Its head selected.
  const HalfedgeMesh bunny = make_bunny();
  double top = -1e300, bottom = 1e300;
  for (const Vec3& p : bunny.positions())
    top = std::max(top, p.y()), bottom = std::min(bottom, p.y());
  const std::vector<uint8_t> head = select_above(bunny, 1, bottom + 0.7 * (top - bottom));
  for (const HalfedgeMesh& fine : {subdivide_loop(bunny, adaptive(2, head), quiet),
                                   subdivide_butterfly(bunny, adaptive(2, head), quiet)}) {
    EXPECT_MESH_VALID(fine);
    EXPECT_EQ(genus(fine), genus(bunny));
    EXPECT_EQ(boundary_loops(fine).size(), boundary_loops(bunny).size());
    EXPECT_EQ(moved_outside(bunny, fine, head), 0u);
    const size_t selected = faces_selected(bunny, head);
    EXPECT_GT(fine.n_faces(), bunny.n_faces() + 6 * selected);
    EXPECT_LT(fine.n_faces(), bunny.n_faces() + 16 * selected);
  }
  // Butterfly interpolates: every old vertex stays, selected or not.
  const HalfedgeMesh butterfly = subdivide_butterfly(bunny, adaptive(2, head), quiet);
  for (VertexId v : bunny.vertices()) EXPECT_EQ(butterfly.position(v), bunny.position(v));
}

TEST(AdaptiveSubdivision, CatmullClarkLeavesTransitionPolygons) {
  const HalfedgeMesh cube = make_cube(2.0, 4, true);
  const std::vector<uint8_t> top = select_above(cube, 2, 0.1);
  const HalfedgeMesh fine = subdivide_catmull_clark(cube, adaptive(2, top), quiet);
  EXPECT_MESH_VALID(fine);
  EXPECT_EQ(genus(fine), 0);
  EXPECT_EQ(moved_outside(cube, fine, top), 0u);
  size_t quads = 0, more = 0;
  for (FaceId f : fine.faces()) (fine.valence(f) == 4 ? quads : more) += 1;
  // The quads next to the refined region take the edge points as corners: pentagons and up.
  EXPECT_GT(more, 0u);
  EXPECT_GT(quads, 4 * faces_selected(cube, top));
  for (FaceId f : fine.faces()) EXPECT_GE(fine.valence(f), 4u);
}

TEST(AdaptiveSubdivision, Sqrt3NeedsNoClosure) {
  const HalfedgeMesh sphere = make_icosphere(1.0, 3);
  const std::vector<uint8_t> upper = select_above(sphere, 2, 0.0);
  // One level: each selected face into three, the others whole.
  const HalfedgeMesh one = subdivide_sqrt3(sphere, adaptive(1, upper), quiet);
  EXPECT_MESH_VALID(one);
  EXPECT_EQ(one.n_faces(), sphere.n_faces() + 2 * faces_selected(sphere, upper));
  const HalfedgeMesh fine = subdivide_sqrt3(sphere, adaptive(3, upper), quiet);
  EXPECT_MESH_VALID(fine);
  EXPECT_EQ(genus(fine), 0);
  EXPECT_EQ(moved_outside(sphere, fine, upper), 0u);
  EXPECT_GT(smallest_angle(fine), 0.3 * smallest_angle(sphere));
}

TEST(AdaptiveSubdivision, DooSabinRefinesUpToAFixedRim) {
  // The rim of the selection is cut like a sharp edge between corners: the refined side reaches
  // the rim's vertices and midpoints, which the faces outside take as extra corners.
  const HalfedgeMesh quads =
      subdivide_catmull_clark(make_icosphere(1.0, 1), adaptive(1, {}), quiet);
  const std::vector<uint8_t> upper = select_above(quads, 2, 0.0);
  const HalfedgeMesh fine = subdivide_doo_sabin(quads, adaptive(2, upper), quiet);
  EXPECT_MESH_VALID(fine);
  EXPECT_EQ(genus(fine), 0);
  EXPECT_EQ(boundary_loops(fine).size(), 0u);
  // The faces well below the selection are the coarse ones, and their vertices did not move.
  size_t below = 0, coarse_below = 0;
  for (FaceId f : fine.faces()) below += face_centroid(fine, f).z() < -0.3;
  for (FaceId f : quads.faces()) coarse_below += face_centroid(quads, f).z() < -0.3;
  EXPECT_EQ(below, coarse_below);
  size_t unselected = 0, found = 0;
  for (VertexId v : quads.vertices()) {
    if (upper[v.idx()]) continue;
    ++unselected;
    for (VertexId w : fine.vertices()) {
      if (fine.position(w) == quads.position(v)) {
        ++found;
        break;
      }
    }
  }
  EXPECT_EQ(found, unselected);
  // The selected half grew by more than one Doo-Sabin level would make.
  const size_t selected = faces_selected(quads, upper);
  EXPECT_GT(fine.n_faces(), quads.n_faces() + 3 * selected);
  EXPECT_LT(fine.n_faces(), quads.n_faces() + 20 * selected);
}

TEST(AdaptiveSubdivision, CarriesTextureCoordinatesThroughTheTransition) {
  // Corner UVs equal to the positions on a flat grid: midpoint subdivision keeps them equal on
  // the refined part, the transition faces and the rest.
  HalfedgeMesh grid = make_grid(6, 6, 1.0, 1.0, false);
  auto uv = grid.add_halfedge_property<Vec2>("h:texcoord");
  for (HalfedgeId h : grid.halfedges())
    if (!grid.is_boundary(h)) uv[h] = grid.position(grid.to_vertex(h)).head<2>();
  const HalfedgeMesh fine =
      subdivide_midpoint(grid, adaptive(2, select_above(grid, 0, 0.4)), quiet);
  EXPECT_GT(fine.n_faces(), grid.n_faces());
  const auto t = fine.get_halfedge_property<Vec2>("h:texcoord");
  ASSERT_TRUE(t);
  for (HalfedgeId h : fine.halfedges())
    if (!fine.is_boundary(h)) {
      EXPECT_LT((t[h] - fine.position(fine.to_vertex(h)).head<2>()).norm(), 1e-15);
    }
}

TEST(AdaptiveSubdivision, RefusesSelectionsItCannotUse) {
  const HalfedgeMesh sphere = make_icosphere(1.0, 2);
  // A selection of single vertices covers no face.
  std::vector<uint8_t> lonely(sphere.vertices_size(), 0);
  lonely[0] = 1;
  EXPECT_NE(error_of([&] {
              subdivide_loop(sphere, adaptive(1, lonely), quiet);
            }).find("covers no whole face"),
            std::string::npos);
  // Through the registry: a field that is not there is named, and the model is unchanged.
  Model model{sphere, {}};
  const Operation& loop = registry().get("subdivide.loop");
  EXPECT_NE(
      error_of([&] {
        run_operation(
            model, loop,
            loop.parse(std::vector<std::pair<std::string, std::string>>{{"selection", "head"}}),
            quiet);
      }).find("no field 'head'"),
      std::string::npos);
  EXPECT_EQ(model.mesh.n_faces(), sphere.n_faces());
  // A field selects, the way the smoothing operations take one.
  auto field = model.mesh.add_vertex_property<double>("v:upper");
  for (VertexId v : model.mesh.vertices()) field[v] = model.mesh.position(v).z() > 0;
  const OpResult r = run_operation(
      model, loop,
      loop.parse(std::vector<std::pair<std::string, std::string>>{{"selection", "upper"}}), quiet);
  EXPECT_GT(model.mesh.n_faces(), sphere.n_faces());
  EXPECT_LT(model.mesh.n_faces(), 4 * sphere.n_faces());
  EXPECT_EQ(r.figures.at("faces"), model.mesh.n_faces());
}
