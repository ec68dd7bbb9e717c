#include "core/mesh/weld.h"

#include <cmath>
#include <cstring>
#include <unordered_map>

#include "core/error.h"

namespace polylab {

namespace {

struct CellKey {
  int64_t x, y, z;
  bool operator==(const CellKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct CellHash {
  size_t operator()(const CellKey& k) const {
    uint64_t h = uint64_t(k.x) * 0x9E3779B97F4A7C15ull;
    h ^= uint64_t(k.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= uint64_t(k.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return size_t(h ^ (h >> 29));
  }
};

// Identical positions compare by their bits, with -0 and +0 made equal.
CellKey exact_key(const Eigen::Vector3d& p) {
  int64_t k[3];
  for (int i = 0; i < 3; ++i) {
    const double v = p[i] == 0.0 ? 0.0 : p[i];
    std::memcpy(&k[i], &v, sizeof(double));
  }
  return {k[0], k[1], k[2]};
}

}  // namespace

WeldResult weld_vertices(const PolygonSoup& in, const WeldParams& params) {
  if (!(params.tolerance >= 0) || !std::isfinite(params.tolerance))
    throw InputError("the weld tolerance must be a finite number >= 0");
  const size_t n = in.positions.size();
  WeldResult result;
  std::vector<uint32_t>& map = result.new_index;
  map.assign(n, 0);
  std::vector<uint32_t> kept;  // input index of every output vertex
  kept.reserve(n);

  if (params.tolerance == 0) {
    std::unordered_map<CellKey, uint32_t, CellHash> first;
    first.reserve(n);
    for (size_t i = 0; i < n; ++i) {
      auto [it, inserted] = first.emplace(exact_key(in.positions[i]), uint32_t(kept.size()));
      if (inserted) kept.push_back(uint32_t(i));
      map[i] = it->second;
    }
  } else {
    const double cell = params.tolerance;
    const double tol2 = params.tolerance * params.tolerance;
    std::unordered_multimap<CellKey, uint32_t, CellHash> grid;  // cell -> output vertex
    grid.reserve(n);
    auto key_of = [&](const Eigen::Vector3d& p) {
      return CellKey{int64_t(std::floor(p.x() / cell)), int64_t(std::floor(p.y() / cell)),
                     int64_t(std::floor(p.z() / cell))};
    };
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d& p = in.positions[i];
      const CellKey k = key_of(p);
      uint32_t found = UINT32_MAX;
      for (int dx = -1; dx <= 1 && found == UINT32_MAX; ++dx)
        for (int dy = -1; dy <= 1 && found == UINT32_MAX; ++dy)
          for (int dz = -1; dz <= 1 && found == UINT32_MAX; ++dz) {
            auto range = grid.equal_range({k.x + dx, k.y + dy, k.z + dz});
            for (auto it = range.first; it != range.second; ++it)
              if ((in.positions[kept[it->second]] - p).squaredNorm() <= tol2 && it->second < found)
                found = it->second;
          }
      if (found == UINT32_MAX) {
        found = uint32_t(kept.size());
        kept.push_back(uint32_t(i));
        grid.emplace(k, found);
      }
      map[i] = found;
    }
  }
  result.merged = n - kept.size();

  PolygonSoup& out = result.soup;
  out.positions.reserve(kept.size());
  for (uint32_t i : kept) out.positions.push_back(in.positions[i]);
  out.face_offsets = in.face_offsets;
  out.face_vertices.reserve(in.face_vertices.size());
  for (uint32_t v : in.face_vertices) out.face_vertices.push_back(v < n ? map[v] : v);
  out.face_scalars = in.face_scalars;
  out.corner_texcoords = in.corner_texcoords;
  out.warnings = in.warnings;
  if (!in.normals.empty()) {
    out.normals.assign(kept.size(), Eigen::Vector3d::Zero());
    for (size_t i = 0; i < n; ++i) out.normals[map[i]] += in.normals[i];
    for (auto& v : out.normals)
      if (v.norm() > 0) v.normalize();
  }
  if (!in.colors.empty())
    for (uint32_t i : kept) out.colors.push_back(in.colors[i]);
  for (const auto& s : in.vertex_scalars) {
    ScalarField f{s.name, {}};
    for (uint32_t i : kept) f.values.push_back(s.values[i]);
    out.vertex_scalars.push_back(std::move(f));
  }
  if (!in.texcoords.empty()) {
    bool differs = false;
    for (size_t i = 0; i < n && !differs; ++i)
      differs = in.texcoords[i] != in.texcoords[kept[map[i]]];
    if (!differs) {
      for (uint32_t i : kept) out.texcoords.push_back(in.texcoords[i]);
    } else if (out.corner_texcoords.empty()) {
      out.corner_texcoords.reserve(in.face_vertices.size());
      for (uint32_t v : in.face_vertices) out.corner_texcoords.push_back(in.texcoords[v]);
    }
  }
  return result;
}

}  // namespace polylab
