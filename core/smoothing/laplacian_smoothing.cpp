#include "core/smoothing/laplacian_smoothing.h"

#include <algorithm>

#include "core/parallel/parallel_for.h"

namespace polylab {

namespace {

// One explicit step x_i += factor * (sum_j w_ij x_j / sum_j w_ij - x_i) over the one-rings,
// for all movable vertices at once (Jacobi style).
class LaplacianStepper {
 public:
  static constexpr size_t kVerticesPerChunk = 8192;
  LaplacianStepper(HalfedgeMesh& mesh, LaplacianWeights weights, const SmoothingScope& scope)
      : mesh_(mesh),
        weights_(weights),
        adjacency_(vertex_adjacency(mesh)),
        movable_(movable_vertices(mesh, scope)) {}

  void step(double factor) {
    std::vector<Vec3>& x = mesh_.positions();
    if (weights_ == LaplacianWeights::Cotangent) {
      edge_weight_ = cotangent_weights(mesh_);
      for (double& w : edge_weight_) w = std::clamp(w, 1e-3, 1e3);
    }
    next_.resize(x.size());
    // Each vertex's new position from the old ones only: vertices run in parallel.
    parallel_for(x.size(), kVerticesPerChunk, [&](size_t first, size_t last) {
      for (size_t i = first; i < last; ++i) {
        next_[i] = x[i];
        if (!movable_[i]) continue;
        const uint32_t begin = adjacency_.offset[i], end = adjacency_.offset[i + 1];
        Vec3 sum = Vec3::Zero();
        double total = 0;
        if (weights_ == LaplacianWeights::Uniform) {
          for (uint32_t k = begin; k < end; ++k) sum += x[adjacency_.neighbor[k]];
          total = double(end - begin);
        } else {
          for (uint32_t k = begin; k < end; ++k) {
            const double w = edge_weight_[adjacency_.edge[k]];
            sum += w * x[adjacency_.neighbor[k]];
            total += w;
          }
        }
        if (total > 0) next_[i] = x[i] + factor * (sum / total - x[i]);
      }
    });
    x.swap(next_);
  }

 private:
  HalfedgeMesh& mesh_;
  LaplacianWeights weights_;
  VertexAdjacency adjacency_;
  std::vector<uint8_t> movable_;
  std::vector<double> edge_weight_;
  std::vector<Vec3> next_;
};

}  // namespace

void smooth_laplacian(HalfedgeMesh& mesh, const LaplacianSmoothingParams& params,
                      Progress& progress) {
  if (params.iterations < 0) throw InputError("iterations must not be negative");
  if (!(params.lambda > 0 && params.lambda <= 1)) throw InputError("lambda must be in (0, 1]");
  LaplacianStepper stepper(mesh, params.weights, params.scope);
  for (int i = 0; i < params.iterations; ++i) {
    progress.step(double(i) / params.iterations, "smoothing");
    stepper.step(params.lambda);
  }
  check_positions_finite(mesh, "Laplacian smoothing");
}

void smooth_taubin(HalfedgeMesh& mesh, const TaubinParams& params, Progress& progress) {
  if (params.iterations < 0) throw InputError("iterations must not be negative");
  if (!(params.lambda > 0 && params.lambda <= 1)) throw InputError("lambda must be in (0, 1]");
  if (!(params.mu < -params.lambda && params.mu >= -1.5))
    throw InputError(
        "mu must be below -lambda (and not below -1.5), for example -0.53 with lambda 0.5");
  LaplacianStepper stepper(mesh, params.weights, params.scope);
  for (int i = 0; i < params.iterations; ++i) {
    progress.step(double(i) / params.iterations, "smoothing");
    stepper.step(params.lambda);
    stepper.step(params.mu);
  }
  check_positions_finite(mesh, "Taubin smoothing");
}

}  // namespace polylab
