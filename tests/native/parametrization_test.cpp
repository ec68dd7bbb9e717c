// Parametrization: cutting to discs, the fixed- and free-boundary flattenings, distortion.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <complex>
#include <random>

#include "core/io/io.h"
#include "core/mesh/build.h"
#include "core/mesh/measures.h"
#include "core/mesh/topology.h"
#include "core/ops/registry.h"
#include "core/parametrization/arap.h"
#include "core/parametrization/atlas.h"
#include "core/parametrization/chart_geometry.h"
#include "core/parametrization/disc_cut.h"
#include "core/parametrization/distortion.h"
#include "core/parametrization/fixed_boundary.h"
#include "core/parametrization/lscm.h"
#include "core/samples/samples.h"
#include "test_util.h"

using namespace polylab;

namespace {

// A planar grid over [0,1]^2 whose interior vertices are jittered within the plane: boundary
// vertices stay evenly spaced, so arc length puts them back where they were.
HalfedgeMesh jittered_grid(int n, unsigned seed = 7) {
  HalfedgeMesh grid = make_grid(n, n);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.3 / n, 0.3 / n);
  for (VertexId v : grid.vertices())
    if (!grid.is_boundary(v)) grid.position(v) += Vec3(jitter(rng), jitter(rng), 0);
  return grid;
}

// A sheet rolled three quarters around a cylinder: made of planar rectangles with four right
// angles at every vertex, so it is exactly developable.
HalfedgeMesh rolled_sheet(int nu, int nv) {
  std::vector<Vec3> positions;
  std::vector<std::vector<uint32_t>> faces;
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) {
      const double angle = 1.5 * M_PI * i / nu;
      positions.emplace_back(std::cos(angle), std::sin(angle), 2.0 * j / nv);
    }
  auto id = [&](int i, int j) { return uint32_t(j * (nu + 1) + i); };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return mesh_from_polygons(positions, faces);
}

// The northern cap of a sphere (a non-developable disc).
HalfedgeMesh spherical_cap(double min_z) {
  HalfedgeMesh sphere = make_icosphere(1.0, 4);
  for (FaceId f : sphere.faces())
    if (face_centroid(sphere, f).z() < min_z) sphere.delete_face(f);
  sphere.garbage_collection();
  return sphere;
}

size_t flipped(const HalfedgeMesh& disc, const std::vector<Vec2>& uv) {
  size_t n = 0;
  for (FaceId f : disc.faces()) {
    const auto v = triangle_vertices(disc, f);
    if (!(signed_area2(uv[v[0].idx()], uv[v[1].idx()], uv[v[2].idx()]) > 0)) ++n;
  }
  return n;
}

// Largest distance of uv from the best similarity image of the mesh's (x, y): the residual
// of the complex least-squares fit uv = a z + b.
double similarity_residual(const HalfedgeMesh& planar, const std::vector<Vec2>& uv) {
  using C = std::complex<double>;
  const size_t n = planar.vertices_size();
  C mz = 0, mw = 0;
  for (VertexId v : planar.vertices()) {
    mz += C(planar.position(v).x(), planar.position(v).y());
    mw += C(uv[v.idx()].x(), uv[v.idx()].y());
  }
  mz /= double(n);
  mw /= double(n);
  C num = 0;
  double den = 0;
  for (VertexId v : planar.vertices()) {
    const C z = C(planar.position(v).x(), planar.position(v).y()) - mz;
    const C w = C(uv[v.idx()].x(), uv[v.idx()].y()) - mw;
    num += std::conj(z) * w;
    den += std::norm(z);
  }
  const C a = num / den;
  double worst = 0;
  for (VertexId v : planar.vertices()) {
    const C z = C(planar.position(v).x(), planar.position(v).y()) - mz;
    const C w = C(uv[v.idx()].x(), uv[v.idx()].y()) - mw;
    worst = std::max(worst, std::abs(a * z - w) / std::abs(a));
  }
  return worst;
}

HalfedgeMesh with_uvs(const HalfedgeMesh& disc, const std::vector<Vec2>& uv) {
  HalfedgeMesh out = disc;
  auto t = out.vertex_property<Vec2>("v:texcoord");
  for (VertexId v : out.vertices()) t[v] = uv[v.idx()];
  return out;
}

}  // namespace

TEST(DiscCut, DiscsStayWholeAndClosedSurfacesBecomeDiscs) {
  Progress progress;
  const DiscCut grid = cut_to_discs(make_grid(8, 8), progress);
  ASSERT_EQ(grid.charts.size(), 1u);
  EXPECT_TRUE(grid.seam_edges.empty());
  EXPECT_EQ(grid.charts[0].disc.n_vertices(), 81u);

  struct Case {
    const char* name;
    HalfedgeMesh mesh;
  };
  Case cases[] = {{"sphere", make_icosphere(1.0, 3)},
                  {"torus", make_torus(1.0, 0.4, 48, 24)},
                  {"tube (two boundaries)", make_cylinder(1.0, 2.0, 32, 16)},
                  {"bunny", make_bunny()}};
  for (Case& c : cases) {
    const DiscCut cut = cut_to_discs(c.mesh, progress);
    ASSERT_EQ(cut.charts.size(), 1u) << c.name;
    const HalfedgeMesh& disc = cut.charts[0].disc;
    EXPECT_EQ(euler_characteristic(disc), 1) << c.name;
    EXPECT_EQ(boundary_loops(disc).size(), 1u) << c.name;
    EXPECT_EQ(disc.n_faces(), c.mesh.n_faces()) << c.name;
    EXPECT_FALSE(cut.seam_edges.empty()) << c.name;
    // Short seams: far fewer seam edges than edges.
    EXPECT_LT(cut.seam_edges.size(), c.mesh.n_edges() / 20) << c.name;
    for (VertexId v : disc.vertices())
      EXPECT_EQ(disc.position(v), c.mesh.position(VertexId(cut.charts[0].mesh_vertex[v.idx()])));
  }
}

TEST(FixedBoundary, TutteAndMeanValueEmbedDiscsOnTheCircle) {
  Progress progress;
  const DiscCut bunny_cut = cut_to_discs(make_bunny(), progress);
  const HalfedgeMesh discs[] = {spherical_cap(0.2), jittered_grid(20), bunny_cut.charts[0].disc};
  for (const HalfedgeMesh& disc : discs)
    for (FlatteningWeights w : {FlatteningWeights::Uniform, FlatteningWeights::MeanValue}) {
      const std::vector<Vec2> uv =
          flatten_fixed_boundary(disc, {w, BoundaryShape::Circle}, progress);
      EXPECT_EQ(flipped(disc, uv), 0u);
      double off_circle = 0;
      for (VertexId v : disc_boundary(disc))
        off_circle = std::max(off_circle, std::abs((uv[v.idx()] - Vec2(0.5, 0.5)).norm() - 0.5));
      EXPECT_LT(off_circle, 1e-14);
      for (VertexId v : disc.vertices())
        if (!disc.is_boundary(v)) {
          EXPECT_LT((uv[v.idx()] - Vec2(0.5, 0.5)).norm(), 0.5);
        }
    }
}

TEST(FixedBoundary, HarmonicReproducesAPlanarMesh) {
  const HalfedgeMesh grid = jittered_grid(16);
  Progress progress;
  // The square boundary puts the evenly spaced boundary back in place; cotangent weights
  // reproduce linear functions, so the interior follows exactly.
  const std::vector<Vec2> uv =
      flatten_fixed_boundary(grid, {FlatteningWeights::Cotangent, BoundaryShape::Square}, progress);
  EXPECT_LT(similarity_residual(grid, uv), 1e-8);
  // Mean-value weights reproduce planar meshes as well (Floater 2003); uniform ones do not.
  EXPECT_LT(similarity_residual(
                grid, flatten_fixed_boundary(
                          grid, {FlatteningWeights::MeanValue, BoundaryShape::Square}, progress)),
            1e-8);
  EXPECT_GT(similarity_residual(
                grid, flatten_fixed_boundary(
                          grid, {FlatteningWeights::Uniform, BoundaryShape::Square}, progress)),
            1e-4);
}

TEST(Lscm, ReproducesAPlanarMeshAndFlattensADevelopableOneIsometrically) {
  Progress progress;
  HalfedgeMesh planar = jittered_grid(16);
  // An irregular outline too: drop a corner's triangles.
  for (FaceId f : planar.faces())
    if (face_centroid(planar, f).x() + face_centroid(planar, f).y() < 0.3) planar.delete_face(f);
  planar.garbage_collection();
  EXPECT_LT(similarity_residual(planar, flatten_lscm(planar, progress)), 1e-8);

  const HalfedgeMesh sheet = rolled_sheet(40, 20);
  const DistortionReport d = measure_uv_distortion(with_uvs(sheet, flatten_lscm(sheet, progress)));
  EXPECT_LT(d.angle_max, 1e-6);
  EXPECT_LT(d.area_max, 1e-6);
  EXPECT_EQ(d.flipped, 0u);
}

TEST(Arap, LowersAreaDistortionBelowLscmOnACap) {
  const HalfedgeMesh cap = spherical_cap(-0.3);
  Progress progress;
  const std::vector<Vec2> lscm = flatten_lscm(cap, progress);
  ArapReport report;
  const std::vector<Vec2> arap = flatten_arap(cap, lscm, {20}, progress, &report);
  const DistortionReport dl = measure_uv_distortion(with_uvs(cap, lscm));
  const DistortionReport da = measure_uv_distortion(with_uvs(cap, arap));
  EXPECT_LT(report.energy_after, 0.5 * report.energy_before);
  // Local/global rounds never raise the energy (each step minimizes it over its variables).
  ASSERT_EQ(report.energy_per_iteration.size(), 20u);
  EXPECT_LE(report.energy_per_iteration[0], report.energy_before);
  for (size_t i = 1; i < report.energy_per_iteration.size(); ++i)
    EXPECT_LE(report.energy_per_iteration[i], report.energy_per_iteration[i - 1] * (1 + 1e-12))
        << i;
  EXPECT_EQ(report.energy_per_iteration.back(), report.energy_after);
  EXPECT_LT(da.area_mean, 0.5 * dl.area_mean) << da.area_mean << " vs " << dl.area_mean;
  EXPECT_LT(da.stretch_l2, dl.stretch_l2);
  EXPECT_EQ(da.flipped, 0u);
  // LSCM is the more conformal of the two.
  EXPECT_LT(dl.angle_mean, da.angle_mean);
}

TEST(Atlas, ClosedSurfacesGetSeamsAndFoldFreeMeanValueMaps) {
  Progress progress;
  const FixedBoundaryParams mean_value{FlatteningWeights::MeanValue, BoundaryShape::Circle};
  for (HalfedgeMesh mesh : {make_icosphere(1.0, 3), make_torus(1.0, 0.4, 48, 24)}) {
    const AtlasReport atlas = parametrize_atlas(
        mesh,
        [&](const HalfedgeMesh& disc, Progress& p) {
          return flatten_fixed_boundary(disc, mean_value, p);
        },
        progress);
    EXPECT_EQ(atlas.charts, 1u);
    EXPECT_TRUE(atlas.per_corner);
    EXPECT_FALSE(mesh.has_vertex_property("v:texcoord"));
    const DistortionReport d = measure_uv_distortion(mesh);
    EXPECT_EQ(d.flipped, 0u);
    EXPECT_EQ(d.degenerate, 0u);
    EXPECT_EQ(uv_seam_edges(mesh).size(), 2 * atlas.seam_edges);
  }
}

TEST(Atlas, PacksSeveralChartsWithoutOverlap) {
  // Two discs side by side, one twice the size of the other.
  HalfedgeMesh a = make_grid(6, 6), b = make_grid(6, 6, 2.0, 2.0);
  PolygonSoup sa = to_soup(a), sb = to_soup(b);
  const uint32_t offset = uint32_t(sa.positions.size());
  for (const Vec3& p : sb.positions) sa.positions.push_back(p + Vec3(5, 0, 0));
  for (size_t i = 1; i < sb.face_offsets.size(); ++i)
    sa.face_offsets.push_back(sa.face_offsets.back() +
                              (sb.face_offsets[i] - sb.face_offsets[i - 1]));
  for (uint32_t v : sb.face_vertices) sa.face_vertices.push_back(v + offset);
  HalfedgeMesh two = build_mesh(sa).mesh;
  Progress progress;
  const AtlasReport atlas = parametrize_atlas(
      two, [](const HalfedgeMesh& disc, Progress& p) { return flatten_lscm(disc, p); }, progress);
  EXPECT_EQ(atlas.charts, 2u);
  EXPECT_FALSE(atlas.per_corner);
  const auto uv = two.get_vertex_property<Vec2>("v:texcoord");
  ASSERT_TRUE(uv);
  Eigen::AlignedBox2d box_a, box_b;
  double area_a = 0, area_b = 0;
  for (VertexId v : two.vertices()) {
    EXPECT_GE(uv[v].minCoeff(), 0.0);
    EXPECT_LE(uv[v].maxCoeff(), 1.0);
    (v.idx() < offset ? box_a : box_b).extend(uv[v]);
  }
  for (FaceId f : two.faces()) {
    const auto v = triangle_vertices(two, f);
    (v[0].idx() < offset ? area_a : area_b) += 0.5 * signed_area2(uv[v[0]], uv[v[1]], uv[v[2]]);
  }
  // Apart: their UV boxes do not meet, and their areas keep the ratio 1:4.
  EXPECT_FALSE(box_a.intersects(box_b));
  EXPECT_NEAR(area_b / area_a, 4.0, 1e-9);
}

TEST(ParamOperations, ReportDistortionAndExportUvsWithSeams) {
  Model model{make_icosphere(1.0, 3), {}};
  const Operation& op = registry().get("param.lscm");
  Progress progress;
  const OpResult r = run_operation(model, op, op.parse(nlohmann::json::object()), progress);
  EXPECT_EQ(r.figures["charts"], 1);
  EXPECT_EQ(r.figures["flipped_triangles"], 0);
  EXPECT_GT(r.figures["seam_edges"].get<double>(), 0);
  EXPECT_EQ(r.figures["angle_distortion"]["location"], "face");
  ASSERT_TRUE(model.mesh.has_halfedge_property("h:texcoord"));

  // OBJ keeps the seams as per-corner vt; glTF splits the seam vertices.
  const auto obj = write_mesh(model.mesh, FileFormat::Obj);
  const HalfedgeMesh back = read_mesh(obj, "uv.obj").mesh;
  const auto t0 = model.mesh.get_halfedge_property<Vec2>("h:texcoord");
  const auto t1 = back.get_halfedge_property<Vec2>("h:texcoord");
  ASSERT_TRUE(t1);
  double worst = 0;
  for (FaceId f : model.mesh.faces()) {
    auto h0 = model.mesh.halfedge(f), h1 = back.halfedge(f);
    for (int k = 0; k < 3; ++k, h0 = model.mesh.next(h0), h1 = back.next(h1))
      worst = std::max(worst, (t0[h0] - t1[h1]).norm());
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_EQ(uv_seam_edges(back).size(), uv_seam_edges(model.mesh).size());
  const auto glb = write_mesh(model.mesh, FileFormat::Glb);
  const HalfedgeMesh from_glb = read_mesh(glb, "uv.glb").mesh;
  EXPECT_TRUE(from_glb.has_vertex_property("v:texcoord") ||
              from_glb.has_halfedge_property("h:texcoord"));
  EXPECT_EQ(from_glb.n_faces(), model.mesh.n_faces());

  // ARAP from either start, with its progress rising to 1.
  std::vector<double> seen;
  Progress watched([&](double f, const std::string&) { seen.push_back(f); }, nullptr,
                   std::chrono::milliseconds(0));
  Model cap{spherical_cap(0.0), {}};
  const Operation& arap = registry().get("param.arap");
  for (const char* init : {"lscm", "mean_value"}) {
    seen.clear();
    const OpResult a =
        run_operation(cap, arap, arap.parse(nlohmann::json{{"init", init}}), watched);
    EXPECT_LT(a.figures["energy_after"].get<double>(), a.figures["energy_before"].get<double>());
    EXPECT_EQ(a.figures["flipped_triangles"], 0) << init;
    ASSERT_GT(seen.size(), 5u);
    for (size_t i = 1; i < seen.size(); ++i) {
      EXPECT_GE(seen[i], seen[i - 1]) << init << " step " << i;
    }
    EXPECT_EQ(seen.back(), 1.0);
  }
}

TEST(ParamOperations, BadInputGetsAClearErrorAndChangesNothing) {
  Progress progress;
  // A degenerate triangle (zero area) in a grid.
  HalfedgeMesh grid = make_grid(4, 4);
  const VertexId a = grid.to_vertex(grid.halfedge(FaceId(5)));
  const VertexId b = grid.to_vertex(grid.next(grid.halfedge(FaceId(5))));
  grid.position(a) = grid.position(b);
  Model model{grid, {}};
  const Operation& op = registry().get("param.mean_value");
  const std::string e =
      error_of([&] { run_operation(model, op, op.parse(nlohmann::json::object()), progress); });
  EXPECT_NE(e.find("degenerate"), std::string::npos) << e;
  EXPECT_NE(e.find("mesh.clean"), std::string::npos) << e;
  EXPECT_FALSE(model.mesh.has_vertex_property("v:texcoord"));
  Model quads{make_grid(4, 4, 1.0, 1.0, true), {}};
  EXPECT_NE(error_of([&] {
              run_operation(quads, op, op.parse(nlohmann::json::object()), progress);
            }).find("mesh.triangulate"),
            std::string::npos);
  EXPECT_NE(error_of([&] { measure_uv_distortion(make_grid(2, 2)); }).find("no texture"),
            std::string::npos);
}
