#include "core/geometry/best_fit_plane.h"

#include <cmath>

namespace polylab {

namespace {

// The eigenvectors of a symmetric 3 x 3 matrix by cyclic Jacobi rotations (Golub and Van
// Loan, sec. 8.5), in plain scalar arithmetic with a fixed number of sweeps: a library solver
// vectorizes differently in the CLI and in the browser, and the plane decides what the
// Delaunay operations see, so both must get the same bits. Columns of `vectors` by ascending
// eigenvalue.
void symmetric_eigenvectors(double a[3][3], double vectors[3][3]) {
  double v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int sweep = 0; sweep < 16; ++sweep)
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (a[p][q] == 0) continue;
        // The rotation that zeroes a[p][q]: t = tan of its angle, the smaller root.
        const double theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        const double t = (theta >= 0 ? 1 : -1) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1 / std::sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < 3; ++k) {  // columns p, q of a
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {  // rows p, q
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        a[p][q] = a[q][p] = 0;
        for (int k = 0; k < 3; ++k) {
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
  int order[3] = {0, 1, 2};
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j)
      if (a[order[j]][order[j]] < a[order[i]][order[i]]) std::swap(order[i], order[j]);
  for (int k = 0; k < 3; ++k)
    for (int c = 0; c < 3; ++c) vectors[k][c] = v[k][order[c]];
}

}  // namespace

PlaneFrame best_fit_plane(const std::vector<Vec3>& points) {
  PlaneFrame frame;
  if (points.empty()) return frame;
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : points) mean += p;
  mean /= double(points.size());
  double covariance[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  for (const Vec3& p : points) {
    const Vec3 d = p - mean;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) covariance[i][j] += d[i] * d[j];
  }
  double vectors[3][3];
  symmetric_eigenvectors(covariance, vectors);
  // Eigenvalues ascending: the normal has the least spread.
  frame.origin = mean;
  frame.normal = Vec3(vectors[0][0], vectors[1][0], vectors[2][0]);
  frame.u = Vec3(vectors[0][2], vectors[1][2], vectors[2][2]);
  frame.v = frame.normal.cross(frame.u);
  return frame;
}

}  // namespace polylab
