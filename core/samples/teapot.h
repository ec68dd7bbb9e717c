// The control points of the Utah teapot's 32 bicubic Bézier patches (Newell 1975), for the
// sample `teapot-patches`.
#pragma once

#include <array>
#include <cstdint>

namespace polylab {

/// Per patch, its 4 x 4 control points row by row, as 1-based indices into kTeapotPoints.
extern const std::array<std::array<uint16_t, 16>, 32> kTeapotPatches;
/// The control points, z up.
extern const std::array<std::array<double, 3>, 306> kTeapotPoints;

}  // namespace polylab
