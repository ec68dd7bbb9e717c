// What the readers say about files they could read only in part, and the triangle strips two
// formats share. One wording for every format, so a user learns it once: a load never drops
// data silently, it lists in its warnings what it skipped and where a file ends early.
#pragma once

#include <cstdint>
#include <string>

#include "core/mesh/polygon_soup.h"

namespace polylab {

/// 33177 -> "33,177".
std::string count_with_separators(uint64_t n);

/// "the file ends inside its vertex block (WHERE); loaded 3 of its 5 vertices as a point
/// cloud". `where` is "line N" or "byte N"; `declared` is 0 when the file does not say.
std::string ends_inside_vertices(const std::string& where, size_t loaded, uint64_t declared);

/// "the file ends inside its face block (WHERE); loaded 7 of its 9 faces" (`declared` 0: the
/// file does not say, and the cut face was dropped).
std::string ends_inside_faces(const std::string& where, size_t loaded, uint64_t declared);

/// Appends a triangle strip as triangles: strip[k], strip[k+1], strip[k+2] with every other
/// one flipped so that all keep the strip's winding; `restart` (when `use_restart`) starts a new
/// strip, and triangles that use a vertex twice (the strips' way of turning) are dropped.
/// Returns the number of degenerate triangles dropped.
size_t append_triangle_strip(PolygonSoup& soup, const int64_t* strip, size_t count,
                             bool use_restart, int64_t restart = -1);

}  // namespace polylab
