#include "core/splines/control_net.h"

#include <deque>
#include <string>
#include <unordered_map>

namespace polylab {

namespace {

[[noreturn]] void not_a_grid(const std::string& why) {
  throw InputError("the control net must be a rectangular grid of quads: " + why);
}

// The grid of the sheet whose corner is `corner`, placing its faces in `done`.
ControlGrid walk_sheet(const HalfedgeMesh& net, VertexId corner, std::vector<char>& done) {
  // Grid coordinates spread over the quads: a quad p0 p1 p2 p3 whose p0 -> p1 steps by s in the
  // grid has p3 = p0 + r(s) and p2 = p1 + r(s), r the quarter turn of the first quad.
  std::unordered_map<uint32_t, std::pair<int, int>> at;
  auto placed = [&](VertexId v) { return at.count(v.idx()) > 0; };
  const HalfedgeId out = net.halfedge(corner);    // the outgoing boundary halfedge
  const HalfedgeId first = net.ccw_rotated(out);  // into the corner's quad, along one side
  // In the corner's quad, `first` runs corner -> a: call that +j; the quad's last corner is +i.
  at[corner.idx()] = {0, 0};
  at[net.to_vertex(first).idx()] = {0, 1};
  auto turn = [](int di, int dj) { return std::pair<int, int>{dj, -di}; };  // (0,1) -> (1,0)
  std::deque<FaceId> queue{net.face(first)};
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
      if (placed(net.from_vertex(h[s])) && placed(net.to_vertex(h[s]))) {
        side = s;
        break;
      }
    if (side < 0) continue;  // reached again from a placed neighbour
    done[f.idx()] = 1;
    const VertexId p0 = net.from_vertex(h[side]), p1 = net.to_vertex(h[side]);
    const auto [i0, j0] = at[p0.idx()];
    const auto [i1, j1] = at[p1.idx()];
    const int di = i1 - i0, dj = j1 - j0;
    if (std::abs(di) + std::abs(dj) != 1)
      not_a_grid("its quads do not line up in rows and columns");
    const auto [ti, tj] = turn(di, dj);
    const VertexId p2 = net.to_vertex(h[(side + 1) % 4]), p3 = net.to_vertex(h[(side + 2) % 4]);
    const std::pair<VertexId, std::pair<int, int>> want[2] = {{p2, {i1 + ti, j1 + tj}},
                                                              {p3, {i0 + ti, j0 + tj}}};
    for (const auto& [v, ij] : want) {
      const auto [it, fresh] = at.emplace(v.idx(), ij);
      if (!fresh && it->second != ij)
        not_a_grid("vertex " + std::to_string(v.idx()) + " is reached at two places of the grid");
    }
    for (HalfedgeId g : h) {
      const FaceId n = net.face(net.opposite(g));
      if (n.is_valid() && !done[n.idx()]) queue.push_back(n);
    }
  }
  int rows = 0, columns = 0;
  for (const auto& [v, ij] : at) {
    if (ij.first < 0 || ij.second < 0) not_a_grid("its quads fold back over its corner");
    rows = std::max(rows, ij.first + 1);
    columns = std::max(columns, ij.second + 1);
  }
  ControlGrid grid;
  grid.rows = size_t(rows);
  grid.columns = size_t(columns);
  grid.vertices.assign(grid.rows * grid.columns, VertexId());
  for (const auto& [v, ij] : at) {
    VertexId& slot = grid.vertices[size_t(ij.first) * grid.columns + size_t(ij.second)];
    if (slot.is_valid()) not_a_grid("two vertices share a place in the grid");
    slot = VertexId(v);
  }
  for (const VertexId& v : grid.vertices)
    if (!v.is_valid()) not_a_grid("it has a hole: the grid is not full");
  return grid;
}

}  // namespace

std::vector<ControlGrid> control_grids(const HalfedgeMesh& net) {
  if (net.n_faces() == 0) not_a_grid("this model has no faces");
  for (FaceId f : net.faces())
    if (net.valence(f) != 4)
      not_a_grid("face " + std::to_string(f.idx()) + " has " + std::to_string(net.valence(f)) +
                 " sides");
  // Sheet by sheet, each walked from its first corner (a boundary vertex of one face) that no
  // earlier sheet reached.
  std::vector<char> done(net.faces_size(), 0);
  std::vector<ControlGrid> grids;
  for (VertexId v : net.vertices()) {
    if (net.is_isolated(v) || !net.is_boundary(v) || net.faces(v).size() != 1) continue;
    if (done[net.face(net.ccw_rotated(net.halfedge(v))).idx()]) continue;
    grids.push_back(walk_sheet(net, v, done));
  }
  if (grids.empty()) not_a_grid("it has no corner (a boundary vertex of a single quad)");
  for (FaceId f : net.faces())
    if (!done[f.idx()])
      not_a_grid(grids.size() == 1
                     ? "it is not one connected sheet of quads"
                     : "face " + std::to_string(f.idx()) + " is on no sheet with four corners");
  return grids;
}

}  // namespace polylab
