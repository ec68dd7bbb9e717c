// Registration of points.* (OPERATIONS.md): sampling, downsampling, outlier removal, normals.
#include <cmath>

#include "core/mesh/measures.h"
#include "core/ops/registry.h"
#include "core/pointcloud/downsample.h"
#include "core/pointcloud/normals.h"
#include "core/pointcloud/outliers.h"
#include "core/pointcloud/point_cloud.h"
#include "core/pointcloud/range_scan.h"
#include "core/pointcloud/subsample.h"
#include "core/samples/samples.h"

namespace polylab {

namespace {

size_t live_vertices(const HalfedgeMesh& m) {
  return m.n_vertices();
}

}  // namespace

void register_pointcloud_operations(Registry& r) {
  r.add({"points.scan",
         "Simulated single-view range scan of this mesh: the first hits of a grid of rays from "
         "a viewpoint, with range noise, dropouts and no returns at grazing angles",
         "Simulated range scanning by ray casting (Curless and Levoy 1996, \"A volumetric method "
         "for building complex models from range images\", for the scanner model)",
         Effect::Rebuilds,
         InputKind::Mesh,
         {ParamSpec::number("viewpoint_x", 0, -1e30, 1e30,
                            "Scanner position x; with no viewpoint given, the scanner stands "
                            "1.5 diagonals from the centre along +z",
                            "model units"),
          ParamSpec::number("viewpoint_y", 0, -1e30, 1e30, "Scanner position y", "model units"),
          ParamSpec::number("viewpoint_z", 0, -1e30, 1e30, "Scanner position z", "model units"),
          ParamSpec::number("noise_ratio", 0.001, 0.0, 0.1, "Standard deviation of the range error",
                            "fraction of the bbox diagonal"),
          ParamSpec::integer("resolution", 256, 8, 2048, "Rays per side of the scanner's image",
                             "rays"),
          ParamSpec::number("dropout", 0.05, 0.0, 0.95, "Fraction of returns lost at random"),
          ParamSpec::number("max_incidence", 80, 10, 89.9,
                            "Surfaces seen more obliquely than this return nothing", "degrees"),
          ParamSpec::integer("seed", 1, 0, 1000000000, "Random seed")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           const BoundingBox box = bounding_box(m.mesh);
           RangeScanParams scan;
           const bool given =
               p.is_set("viewpoint_x") || p.is_set("viewpoint_y") || p.is_set("viewpoint_z");
           scan.viewpoint = given ? Vec3(p.number("viewpoint_x"), p.number("viewpoint_y"),
                                         p.number("viewpoint_z"))
                                  : Vec3(box.center() + 1.5 * box.diagonal() * Vec3::UnitZ());
           scan.noise = p.number("noise_ratio") * box.diagonal();
           scan.resolution = int(p.integer("resolution"));
           scan.dropout = p.number("dropout");
           scan.max_incidence_deg = p.number("max_incidence");
           scan.seed = uint64_t(p.integer("seed"));
           RangeScanReport report;
           HalfedgeMesh cloud = simulate_range_scan(m.mesh, scan, ctx.progress, &report);
           if (cloud.n_vertices() == 0)
             throw InputError("the scanner saw nothing: point it at the model");
           m.mesh = std::move(cloud);
           m.repairs = {};
           ctx.figures["points"] = m.mesh.n_vertices();
           ctx.figures["rays"] = report.rays;
           ctx.figures["hits"] = report.hits;
           ctx.figures["lost_grazing"] = report.grazing;
           ctx.figures["lost_dropout"] = report.dropped;
           ctx.figures["viewpoint"] = {scan.viewpoint.x(), scan.viewpoint.y(), scan.viewpoint.z()};
         }});

  r.add({"points.sample",
         "Sample points from a mesh surface, or subsample a point cloud, at random or as a "
         "Poisson-disc (blue-noise) set",
         "Uniform area sampling (Turk 1992, \"Re-tiling polygonal surfaces\"); Yuksel 2015, "
         "\"Sample elimination for generating Poisson disk sample sets\"",
         Effect::Rebuilds,
         InputKind::Any,
         {ParamSpec::integer("count", 10000, 1, 5000000, "Points to produce", "points"),
          ParamSpec::choice("method", {"random", "poisson_disc"}, "poisson_disc",
                            "random: uniform by area; poisson_disc: evenly spread (sample "
                            "elimination from 5x as many)"),
          ParamSpec::integer("seed", 1, 0, 1000000000, "Random seed")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           const size_t count = size_t(p.integer("count"));
           const bool poisson = p.text("method") == "poisson_disc";
           const size_t before = live_vertices(m.mesh);
           SubsampleParams sub;
           sub.count = count;
           sub.method = poisson ? SubsampleMethod::PoissonDisc : SubsampleMethod::Random;
           sub.seed = uint64_t(p.integer("seed"));
           if (m.mesh.n_faces() > 0) {
             // From the surface: candidates with face normals, thinned to `count`.
             SurfaceSampleParams sample;
             sample.count = poisson ? 5 * count : count;
             sample.seed = uint64_t(p.integer("seed"));
             sub.surface_area = surface_area(m.mesh);
             ctx.progress.set_range(0, 0.2);
             HalfedgeMesh candidates = sample_surface(m.mesh, sample);
             ctx.progress.set_range(0.2, 1);
             m.mesh = poisson ? keep_points(candidates, subsample(candidates, sub, ctx.progress))
                              : std::move(candidates);
           } else {
             m.mesh = keep_points(m.mesh, subsample(m.mesh, sub, ctx.progress));
           }
           m.repairs = {};
           ctx.figures["points_before"] = before;
           ctx.figures["points"] = m.mesh.n_vertices();
         }});

  r.add({"points.downsample",
         "Voxel-grid downsampling: one averaged point per occupied cell",
         "Voxel-grid filtering, as in PCL (Rusu and Cousins 2011, \"3D is here: Point Cloud "
         "Library (PCL)\")",
         Effect::Rebuilds,
         InputKind::PointCloud,
         {ParamSpec::number("voxel_ratio", 0.01, 1e-5, 0.5, "Cell size",
                            "fraction of the bbox diagonal")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           const size_t before = m.mesh.n_vertices();
           const double size = p.number("voxel_ratio") * bounding_box(m.mesh).diagonal();
           m.mesh = voxel_downsample(m.mesh, {size});
           ctx.figures["points_before"] = before;
           ctx.figures["points"] = m.mesh.n_vertices();
           ctx.figures["voxel_size"] = size;
         }});

  r.add({"points.remove_outliers",
         "Statistical (mean neighbour distance) or radius (neighbour count) outlier removal",
         "Rusu, Marton, Blodow, Dolha and Beetz 2008, \"Towards 3D point cloud based object maps "
         "for household environments\"",
         Effect::Rebuilds,
         InputKind::PointCloud,
         {ParamSpec::choice("method", {"statistical", "radius"}, "statistical",
                            "statistical: far from its k neighbours; radius: too few neighbours"),
          ParamSpec::integer("k", 16, 1, 200, "Neighbours (statistical)"),
          ParamSpec::number("std_ratio", 2.0, 0.0, 20.0,
                            "Threshold in standard deviations above the mean (statistical)"),
          ParamSpec::number("radius_ratio", 0.01, 1e-5, 0.5, "Search radius (radius method)",
                            "fraction of the bbox diagonal"),
          ParamSpec::integer("min_neighbors", 4, 1, 1000,
                             "Fewer neighbours within the radius is an outlier (radius)")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           OutlierParams params;
           params.method =
               p.text("method") == "radius" ? OutlierMethod::Radius : OutlierMethod::Statistical;
           params.k = int(p.integer("k"));
           params.std_ratio = p.number("std_ratio");
           params.radius = p.number("radius_ratio") * bounding_box(m.mesh).diagonal();
           params.min_neighbors = int(p.integer("min_neighbors"));
           const size_t before = m.mesh.n_vertices();
           m.mesh = keep_points(m.mesh, find_inliers(m.mesh, params, ctx.progress));
           if (m.mesh.n_vertices() == 0)
             throw InputError("every point would be removed; loosen the thresholds");
           ctx.figures["removed"] = before - m.mesh.n_vertices();
           ctx.figures["points"] = m.mesh.n_vertices();
         }});

  r.add({"points.normals",
         "Normals by PCA over neighbours, oriented consistently over a minimum spanning tree "
         "(Hoppe et al.) or toward a viewpoint",
         "Hoppe, DeRose, Duchamp, McDonald and Stuetzle 1992, \"Surface reconstruction from "
         "unorganized points\"",
         Effect::Measures,
         InputKind::PointCloud,
         {ParamSpec::integer("k", 12, 3, 200, "Neighbours per point"),
          ParamSpec::choice("orient", {"mst", "viewpoint", "none"}, "mst",
                            "mst: propagate over the neighbour graph (highest point up); "
                            "viewpoint: toward the point below"),
          ParamSpec::number("radius_ratio", 0.0, 0.0, 0.5,
                            "Fit over this radius instead of k neighbours (0: use k)",
                            "fraction of the bbox diagonal"),
          ParamSpec::number("viewpoint_x", 0.0, -1e6, 1e6, "Viewpoint x", "model units"),
          ParamSpec::number("viewpoint_y", 0.0, -1e6, 1e6, "Viewpoint y", "model units"),
          ParamSpec::number("viewpoint_z", 0.0, -1e6, 1e6, "Viewpoint z", "model units")},
         [](Model& m, const ParamValues& p, OpContext& ctx) {
           NormalParams params;
           params.k = int(p.integer("k"));
           const std::string orient = p.text("orient");
           params.orient = orient == "viewpoint" ? NormalOrientation::Viewpoint
                           : orient == "none"    ? NormalOrientation::None
                                                 : NormalOrientation::Mst;
           params.radius = p.number("radius_ratio") * bounding_box(m.mesh).diagonal();
           params.viewpoint =
               Vec3(p.number("viewpoint_x"), p.number("viewpoint_y"), p.number("viewpoint_z"));
           NormalReport report;
           const std::vector<Vec3> normals =
               estimate_normals(m.mesh, params, ctx.progress, &report);
           m.mesh.vertex_property<Vec3>("v:normal").vector() = normals;
           ctx.figures["points"] = m.mesh.n_vertices();
           ctx.figures["trees"] = report.trees;
         }});
}

}  // namespace polylab
