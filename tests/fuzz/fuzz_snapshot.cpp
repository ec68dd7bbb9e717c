// libFuzzer target for snapshots: the model images a workspace file (.polylab) carries, which
// users open like any file. Whatever the bytes, read_snapshot either throws IoError or
// InputError with a message, or returns a valid halfedge mesh (the checks restore_numbering
// makes must never let a wrong numbering through), and what it writes it reads back exactly.
#include <cstdio>
#include <cstdlib>

#include "core/error.h"
#include "core/io/snapshot.h"
#include "core/mesh/validity.h"

using namespace polylab;

namespace {

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz finding: %s: %s\n", what, detail.c_str());
  std::abort();
}

BuildResult round_trip(const BuildResult& model) {
  const std::vector<uint8_t> bytes = write_snapshot(model.mesh, model.report);
  return read_snapshot(ByteView(bytes.data(), bytes.size()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  BuildResult read;
  try {
    read = read_snapshot(ByteView(data, size));
  } catch (const Error& e) {
    if (std::string(e.what()).empty()) finding("snapshot", "an error without a message");
    return 0;
  }
  const ValidityReport validity = check_validity(read.mesh);
  if (!validity.ok()) finding("the restored mesh is invalid", validity.summary());
  // A mesh read from arbitrary bytes may hold two edges between the same vertices, which its
  // faces alone build as one; a mesh built from its faces must come back exactly.
  const BuildResult once = round_trip(read), twice = round_trip(once);
  const HalfedgeMesh &a = once.mesh, &b = twice.mesh;
  if (a.halfedges_size() != b.halfedges_size() || a.vertices_size() != b.vertices_size() ||
      a.faces_size() != b.faces_size())
    finding("round trip", "another number of elements");
  for (HalfedgeId h : a.halfedges())
    if (a.next(h) != b.next(h) || a.to_vertex(h) != b.to_vertex(h) || a.face(h) != b.face(h))
      finding("round trip", "another halfedge numbering");
  for (VertexId v : a.vertices())
    if (a.halfedge(v) != b.halfedge(v)) finding("round trip", "another vertex anchor");
  for (FaceId f : a.faces())
    if (a.halfedge(f) != b.halfedge(f)) finding("round trip", "another face anchor");
  return 0;
}
