// What the web app's 2D Delaunay view draws: a point set in the plane with its convex hull, its
// (constrained) Delaunay triangulation and its Voronoi cells, as the core's own algorithms make
// them, and the step-through of the same points inserted one by one with Lawson's flips
// (lawson_trace.h): at each step the triangulation so far, and the triangle and circumcircle
// that the step's decision was about. Requests and drawings cross the wasm boundary as JSON
// (PlanarRequest and PlanarDrawing in core/ops/boundary_schema.cpp).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/delaunay/lawson_trace.h"

namespace polylab {

struct PlanarRequest {
  std::vector<Vec2> points;
  std::vector<std::pair<uint32_t, uint32_t>> segments;  // constraints, by point index
  /// The step of the insertion to show, 0 to the number of steps; past the end (or negative)
  /// the finished triangulation, with its constraints.
  long step = -1;
  /// Voronoi cells are clipped to this box, grown to hold every point.
  Vec2 lo{0, 0}, hi{1, 1};
  /// The circumcircle of every triangle too.
  bool circles = false;
};

struct PlanarCircle {
  Vec2 centre{0, 0};
  double radius = 0;
};

struct PlanarDrawing {
  std::vector<std::array<uint32_t, 3>> triangles;    // counter-clockwise
  std::vector<std::array<uint32_t, 2>> constraints;  // kept edges (segments split at points)
  std::vector<PlanarCircle> circles;                 // of the triangles, if asked for
  std::vector<uint32_t> hull;                        // counter-clockwise corners
  std::vector<std::vector<Vec2>> cells;              // Voronoi cells, counter-clockwise
  std::vector<uint32_t> sites;                       // cells[i] is the cell of point sites[i]
  size_t steps = 0;                                  // the insertion's events
  size_t step = 0;  // the one shown; steps for the finished triangulation
  size_t inserted = 0;
  std::optional<LawsonEvent> event;    // the decision at `step`, if not finished
  std::optional<PlanarCircle> circle;  // circumcircle of the event's triangle, if finite
  std::string note;                    // why something is missing: too few points, crossings
};

/// Never an error for points a user can click: what cannot be drawn is said in `note`.
PlanarDrawing draw_planar(const PlanarRequest& request);

/// draw_planar from and to JSON, for the bindings; InputError for a malformed request.
std::string planar_drawing_json(const std::string& request);

}  // namespace polylab
