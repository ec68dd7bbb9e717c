// The textbook insertion algorithm of Bærentzen et al. 2012, ch. 14 (Lawson 1977; Guibas and
// Stolfi 1985), recorded decision by decision for the app's step-through: each point, in the
// order given, is located by a visibility walk (ch. 12); the triangle holding it is split in
// three (or the two beside the edge it lies on in four); then each edge opposite it is flipped
// while the triangle across has it inside its circumcircle. The outside of the hull is closed by
// ghost triangles on a vertex at infinity, whose "circumcircle" is the open half-plane beyond
// their hull edge, so points outside the hull need no enclosing triangle. Every decision is an
// exact predicate. For results, delaunay_2d's cavity insertion in a spatial order is faster; this
// one is for watching, on the small sets a user clicks together.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/delaunay/delaunay_2d.h"

namespace polylab {

struct LawsonEvent {
  enum Kind {
    kInsert,     // `point` lands in `triangle` (a ghost if outside the hull), which splits in three
    kSplitEdge,  // `point` lies on `edge`; the two triangles beside it split in four
    kFlip,       // `triangle`'s circumcircle holds `point`, the corner across `edge`: edge flips
    kDuplicate,  // `point` is at the place of `edge[0]`, already in; it is left out
  };
  Kind kind = kInsert;
  uint32_t point = 0;
  std::array<uint32_t, 3> triangle{};  // counter-clockwise; kInfiniteVertex for a ghost's corner
  std::array<uint32_t, 2> edge{};
};

struct LawsonTrace {
  /// Every decision, in order; empty if all points lie on one line.
  std::vector<LawsonEvent> events;
  /// The finite triangles, counter-clockwise, just before event `upto` (after the last event
  /// if `upto` is past the end).
  std::vector<std::array<uint32_t, 3>> triangles;
  /// The points inserted by then, in order.
  std::vector<uint32_t> inserted;
};

/// Runs the insertion over all points and keeps the triangulation as it was before event
/// `upto`.
LawsonTrace lawson_trace(const std::vector<Vec2>& points, size_t upto);

}  // namespace polylab
