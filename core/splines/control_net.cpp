#include "core/splines/control_net.h"

#include <deque>
#include <string>

namespace polylab {

namespace {

constexpr int kUnset = INT32_MIN;

void fail(const std::string& why) {
  throw InputError("the control net must be a rectangular grid of quads: " + why);
}

}  // namespace

ControlGrid control_grid(const HalfedgeMesh& net) {
  if (net.n_faces() == 0) fail("this model has no faces");
  for (FaceId f : net.faces())
    if (net.valence(f) != 4)
      fail("face " + std::to_string(f.idx()) + " has " + std::to_string(net.valence(f)) + " sides");
  // A corner: a boundary vertex of one face.
  VertexId corner;
  for (VertexId v : net.vertices())
    if (!net.is_isolated(v) && net.is_boundary(v) && net.faces(v).size() == 1) {
      corner = v;
      break;
    }
  if (!corner.is_valid()) fail("it has no corner (a boundary vertex of a single quad)");

  // Grid coordinates spread over the quads: a quad p0 p1 p2 p3 whose p0 -> p1 steps by s in the
  // grid has p3 = p0 + r(s) and p2 = p1 + r(s), r the quarter turn of the first quad.
  std::vector<int> gi(net.vertices_size(), kUnset), gj(net.vertices_size(), kUnset);
  const HalfedgeId out = net.halfedge(corner);    // the outgoing boundary halfedge
  const HalfedgeId first = net.ccw_rotated(out);  // into the corner's quad, along one side
  // In the corner's quad, `first` runs corner -> a: call that +j; the quad's last corner is +i.
  gi[corner.idx()] = 0, gj[corner.idx()] = 0;
  gi[net.to_vertex(first).idx()] = 0, gj[net.to_vertex(first).idx()] = 1;
  auto turn = [](int di, int dj) { return std::pair<int, int>{dj, -di}; };  // (0,1) -> (1,0)
  std::deque<FaceId> queue{net.face(first)};
  std::vector<char> done(net.faces_size(), 0);
  size_t placed_faces = 0;
  while (!queue.empty()) {
    const FaceId f = queue.front();
    queue.pop_front();
    if (done[f.idx()]) continue;
    HalfedgeId h[4];
    int k = 0;
    for (HalfedgeId g : net.halfedges(f)) h[k++] = g;
    // A side with both ends placed.
    int side = -1;
    for (int s = 0; s < 4; ++s)
      if (gi[net.from_vertex(h[s]).idx()] != kUnset && gi[net.to_vertex(h[s]).idx()] != kUnset) {
        side = s;
        break;
      }
    if (side < 0) continue;  // reached again from a placed neighbour
    done[f.idx()] = 1;
    ++placed_faces;
    const VertexId p0 = net.from_vertex(h[side]), p1 = net.to_vertex(h[side]);
    const int di = gi[p1.idx()] - gi[p0.idx()], dj = gj[p1.idx()] - gj[p0.idx()];
    if (std::abs(di) + std::abs(dj) != 1) fail("its quads do not line up in rows and columns");
    const auto [ti, tj] = turn(di, dj);
    const VertexId p2 = net.to_vertex(h[(side + 1) % 4]), p3 = net.to_vertex(h[(side + 2) % 4]);
    const std::pair<VertexId, std::pair<int, int>> want[2] = {
        {p2, {gi[p1.idx()] + ti, gj[p1.idx()] + tj}}, {p3, {gi[p0.idx()] + ti, gj[p0.idx()] + tj}}};
    for (const auto& [v, ij] : want) {
      if (gi[v.idx()] == kUnset) {
        gi[v.idx()] = ij.first, gj[v.idx()] = ij.second;
      } else if (gi[v.idx()] != ij.first || gj[v.idx()] != ij.second) {
        fail("vertex " + std::to_string(v.idx()) + " is reached at two places of the grid");
      }
    }
    for (HalfedgeId g : h) {
      const FaceId n = net.face(net.opposite(g));
      if (n.is_valid() && !done[n.idx()]) queue.push_back(n);
    }
  }
  if (placed_faces != net.n_faces()) fail("it is not one connected sheet of quads");
  int rows = 0, columns = 0;
  for (VertexId v : net.vertices()) {
    if (net.is_isolated(v)) continue;
    if (gi[v.idx()] < 0 || gj[v.idx()] < 0) fail("its quads fold back over its corner");
    rows = std::max(rows, gi[v.idx()] + 1);
    columns = std::max(columns, gj[v.idx()] + 1);
  }
  ControlGrid grid;
  grid.rows = size_t(rows);
  grid.columns = size_t(columns);
  grid.vertices.assign(grid.rows * grid.columns, VertexId());
  for (VertexId v : net.vertices()) {
    if (net.is_isolated(v)) continue;
    VertexId& slot = grid.vertices[size_t(gi[v.idx()]) * grid.columns + size_t(gj[v.idx()])];
    if (slot.is_valid()) fail("two vertices share a place in the grid");
    slot = v;
  }
  for (const VertexId& v : grid.vertices)
    if (!v.is_valid()) fail("it has a hole: the grid is not full");
  return grid;
}

}  // namespace polylab
