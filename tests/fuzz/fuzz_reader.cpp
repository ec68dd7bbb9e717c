// libFuzzer target for one reader, chosen at build time by POLYLAB_FUZZ_FORMAT (CMakeLists.txt
// builds one binary per format). Whatever the bytes, the reader either throws Polylab's IoError
// with a message, or returns a soup that builds into a valid halfedge mesh (or is refused by the
// builder with an InputError) and can be written back in the same format. Anything else is a
// finding: a crash, a sanitizer report, another exception type, a hang (libFuzzer's -timeout) or
// an oversized allocation (-malloc_limit_mb).
#include <cstdio>
#include <cstdlib>

#include "core/error.h"
#include "core/io/io.h"
#include "core/mesh/build.h"
#include "core/mesh/validity.h"

using namespace polylab;

namespace {

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz finding: %s: %s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const FileFormat format = FileFormat::POLYLAB_FUZZ_FORMAT;
  PolygonSoup soup;
  try {
    soup = read_soup(ByteView(data, size), format);
  } catch (const IoError& e) {
    if (std::string(e.what()).empty()) finding("reader", "an error without a message");
    return 0;
  }
  BuildResult built;
  try {
    built = build_mesh(soup);
  } catch (const InputError& e) {
    if (std::string(e.what()).empty()) finding("build", "an error without a message");
    return 0;
  }
  const ValidityReport validity = check_validity(built.mesh);
  if (!validity.ok()) finding("the built mesh is invalid", validity.summary());
  // What Polylab writes, Polylab reads back, with every vertex for the indexed formats.
  std::vector<uint8_t> written;
  try {
    written = write_mesh(built.mesh, format);
  } catch (const IoError&) {
    return 0;  // some models cannot be written in some formats (STL without faces), with a message
  }
  const PolygonSoup again = read_soup(ByteView(written), format);
  const bool indexed = format == FileFormat::Obj || format == FileFormat::Off ||
                       format == FileFormat::Ply || format == FileFormat::Xyz;
  if (indexed && again.positions.size() != built.mesh.n_vertices())
    finding("round trip", std::to_string(built.mesh.n_vertices()) + " vertices written, " +
                              std::to_string(again.positions.size()) + " read back");
  return 0;
}
