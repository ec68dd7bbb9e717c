// The flat boundary type between files, bindings and the halfedge mesh: indexed polygons with
// optional attributes, all in plain arrays. Readers produce it, writers consume it, and the wasm
// layer copies it in and out of typed arrays.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace polylab {

struct ScalarField {
  std::string name;
  std::vector<double> values;
};

/// A colour as the soup keeps it: each channel clamped to [0, 1] (files hold values out of range,
/// such as 1e308 where a colour was expected, and single precision would make them infinite).
inline Eigen::Vector3f unit_rgb(double r, double g, double b) {
  auto unit = [](double c) { return float(c < 0 ? 0 : c > 1 ? 1 : c); };
  return {unit(r), unit(g), unit(b)};
}

/// n at unit length, or zero when n is zero or not finite; scaled by its largest component
/// first, so that normals near the ends of double precision neither overflow nor vanish.
inline Eigen::Vector3d unit_normal(const Eigen::Vector3d& n) {
  const double largest = n.cwiseAbs().maxCoeff();
  if (!(largest > 0) || !std::isfinite(largest)) return Eigen::Vector3d::Zero();
  return (n / largest).normalized();
}

/// True when v is finite in single precision, as float-only formats (STL, glTF) store it.
inline bool fits_float(double v) {
  return std::abs(v) <= double(std::numeric_limits<float>::max());
}

/// The index of the first of count values beyond single precision, or count when none is.
/// Eigen's fixed vectors are plain doubles, so an attribute is read as count * size values.
inline size_t first_beyond_float(const double* values, size_t count) {
  for (size_t i = 0; i < count; ++i)
    if (!fits_float(values[i])) return i;
  return count;
}

struct PolygonSoup {
  std::vector<Eigen::Vector3d> positions;
  /// Face f uses face_vertices[face_offsets[f] .. face_offsets[f+1]); face_offsets starts at 0
  /// and has one entry more than there are faces.
  std::vector<uint32_t> face_offsets{0};
  std::vector<uint32_t> face_vertices;

  // Optional attributes; each is empty when absent, otherwise of the stated length.
  std::vector<Eigen::Vector3d> normals;           // one per vertex
  std::vector<Eigen::Vector3f> colors;            // one per vertex, RGB in [0, 1]
  std::vector<Eigen::Vector2d> texcoords;         // one per vertex
  std::vector<Eigen::Vector2d> corner_texcoords;  // one per entry of face_vertices (seams)
  std::vector<ScalarField> vertex_scalars;        // each one value per vertex
  std::vector<ScalarField> face_scalars;          // each one value per face

  /// What the reader skipped or could not read (elements it does not understand, a file that
  /// ends early), one sentence each, for the load report.
  std::vector<std::string> warnings;

  size_t num_vertices() const { return positions.size(); }
  size_t num_faces() const { return face_offsets.empty() ? 0 : face_offsets.size() - 1; }
  size_t face_size(size_t f) const { return face_offsets[f + 1] - face_offsets[f]; }

  void add_face(std::initializer_list<uint32_t> vertices) {
    face_vertices.insert(face_vertices.end(), vertices);
    face_offsets.push_back(uint32_t(face_vertices.size()));
  }
  template <class It>
  void add_face(It begin, It end) {
    face_vertices.insert(face_vertices.end(), begin, end);
    face_offsets.push_back(uint32_t(face_vertices.size()));
  }
  bool is_triangles() const {
    for (size_t f = 0; f < num_faces(); ++f)
      if (face_size(f) != 3) return false;
    return true;
  }
};

}  // namespace polylab
