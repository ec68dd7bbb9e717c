#include "core/measures/distance.h"

#include <cmath>

#include "core/mesh/measures.h"
#include "core/parallel/parallel_for.h"
#include "core/samples/samples.h"
#include "core/spatial/triangle_bvh.h"

namespace polylab {

namespace {

// Distances from the vertices and area-uniform samples of `from` to the surface of `to`.
OneSidedDistance one_sided(const HalfedgeMesh& from, const TriangleBvh& to,
                           const DistanceParams& params, std::vector<double>* vertex_distance,
                           Progress& progress, double begin, double end, double& sum_sq,
                           size_t& count) {
  OneSidedDistance d;
  std::vector<Vec3> points = sample_surface(from, {params.samples, false, params.seed}).positions();
  const size_t sampled = points.size();
  for (VertexId v : from.vertices())
    if (!from.is_isolated(v)) points.push_back(from.position(v));
  // The closest-point queries in parallel, each into its own slot; the sums after, in order.
  std::vector<double> distance(points.size());
  {
    ProgressStages stage(progress);
    stage(begin, end);
    parallel_for(
        points.size(), 4096,
        [&](size_t first, size_t last) {
          for (size_t i = first; i < last; ++i) distance[i] = to.closest(points[i]).distance;
        },
        &progress, "measuring distances");
  }
  double local_sq = 0, local_sum = 0;
  size_t k = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    const double dist = distance[i];
    d.max = std::max(d.max, dist);
    // RMS and mean over the area-uniform samples only; the vertices add the max.
    if (i < sampled) {
      local_sq += dist * dist;
      local_sum += dist;
      ++k;
    }
  }
  if (vertex_distance) {  // the vertices' distances follow the samples'
    vertex_distance->assign(from.vertices_size(), std::nan(""));
    size_t i = sampled;
    for (VertexId v : from.vertices())
      if (!from.is_isolated(v)) (*vertex_distance)[v.idx()] = distance[i++];
  }
  if (k) {
    d.rms = std::sqrt(local_sq / double(k));
    d.mean = local_sum / double(k);
  }
  sum_sq += local_sq;
  count += k;
  return d;
}

}  // namespace

DistanceReport mesh_distance(const HalfedgeMesh& mesh, const HalfedgeMesh& reference,
                             const DistanceParams& params, Progress& progress) {
  if (mesh.n_faces() == 0 || reference.n_faces() == 0)
    throw InputError("distances between surfaces need two meshes with faces");
  DistanceReport r;
  r.diagonal = bounding_box(reference).diagonal();
  const TriangleBvh to_reference(reference), to_mesh(mesh);
  double sum_sq = 0;
  size_t count = 0;
  r.forward =
      one_sided(mesh, to_reference, params, &r.vertex_distance, progress, 0.0, 0.5, sum_sq, count);
  DistanceParams other = params;
  other.seed = params.seed + 1;
  r.backward = one_sided(reference, to_mesh, other, nullptr, progress, 0.5, 1.0, sum_sq, count);
  r.hausdorff = std::max(r.forward.max, r.backward.max);
  r.rms = count ? std::sqrt(sum_sq / double(count)) : 0;
  return r;
}

}  // namespace polylab
