// Typed element handles: small indices with a distinct invalid value, never pointers.
#pragma once

#include <cstdint>
#include <functional>
#include <ostream>

namespace polylab {

/// "None" in the plain uint32_t index arrays of the algorithms (a face's neighbour, a vertex's
/// copy): the same value as an invalid handle.
inline constexpr uint32_t kNone = UINT32_MAX;
/// The vertex at infinity in the Delaunay triangulations' index arrays: the far corner of the
/// ghost triangles and tetrahedra that close the hull.
inline constexpr uint32_t kInfiniteVertex = UINT32_MAX - 1;

template <class Tag>
class Handle {
 public:
  static constexpr uint32_t kInvalid = UINT32_MAX;

  constexpr Handle() = default;
  constexpr explicit Handle(uint32_t index) : index_(index) {}

  constexpr uint32_t idx() const { return index_; }
  constexpr bool is_valid() const { return index_ != kInvalid; }

  constexpr bool operator==(Handle o) const { return index_ == o.index_; }
  constexpr bool operator!=(Handle o) const { return index_ != o.index_; }
  constexpr bool operator<(Handle o) const { return index_ < o.index_; }

 private:
  uint32_t index_ = kInvalid;
};

struct VertexTag {};
struct HalfedgeTag {};
struct EdgeTag {};
struct FaceTag {};

using VertexId = Handle<VertexTag>;
using HalfedgeId = Handle<HalfedgeTag>;
using EdgeId = Handle<EdgeTag>;
using FaceId = Handle<FaceTag>;

template <class Tag>
std::ostream& operator<<(std::ostream& os, Handle<Tag> h) {
  if (h.is_valid()) return os << h.idx();
  return os << "invalid";
}

}  // namespace polylab

template <class Tag>
struct std::hash<polylab::Handle<Tag>> {
  size_t operator()(polylab::Handle<Tag> h) const noexcept {
    return std::hash<uint32_t>()(h.idx());
  }
};
